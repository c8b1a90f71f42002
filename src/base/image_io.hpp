// PNG output (stb_image_write, from Debian's libstb) and conversions for looking at stages.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace skin {

// Writes an 8-bit PNG, row 0 at the top; throws std::runtime_error naming the file. Writes to
// a temporary name and renames, so a reader never sees a half-written image.
void writePng(const std::string& path, int width, int height, int channels,
              const std::vector<std::uint8_t>& pixels);

// Linear RGBA floats -> displayable sRGB RGBA8 with the final pass's tone map; alpha -> 255.
std::vector<std::uint8_t> linearToDisplayRgba8(const std::vector<float>& rgba, float scale);

// Flips rows (GL's bottom-first read-back <-> top-first images).
template <typename T>
std::vector<T> flipRows(const std::vector<T>& pixels, int width, int height, int channels) {
  std::vector<T> out(pixels.size());
  const std::size_t row = static_cast<std::size_t>(width) * channels;
  for (int y = 0; y < height; ++y) {
    std::copy(pixels.begin() + static_cast<std::ptrdiff_t>(y * row),
              pixels.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
              out.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * row));
  }
  return out;
}

// The final pass's tone map and sRGB encode, on the CPU (tests and reference images).
float toneMap(float linear);
float srgbEncode(float linear);
float srgbDecode(float encoded);

}  // namespace skin
