// Image files, the one place stb is compiled (Debian's libstb, with internal linkage so that
// tinygltf's shared library, which carries its own, cannot clash with it): PNG encoding and
// writing, PNG/JPEG decoding (the two formats glTF 2.0 allows), and conversions for looking at
// stages.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/tone_map.hpp"

namespace skin {

// 8 bits per channel, row 0 at the top, channels interleaved.
struct DecodedImage {
  int width = 0;
  int height = 0;
  int channels = 0;  // 1..4
  std::vector<std::uint8_t> pixels;
};

struct ImageHeader {
  int width = 0;
  int height = 0;
  int channels = 0;  // as stored in the file
};

// Reads a PNG or JPEG header only, so a caller can refuse an image by its size before it is
// allocated. false with stb's reason in *why.
bool readPngOrJpegHeader(const std::uint8_t* bytes, std::size_t size, ImageHeader* header,
                         std::string* why);

// Decodes a PNG or JPEG at 8 bits per channel: `channels` 0 keeps the file's channel count, 1..4
// converts to that many. false with stb's reason in *why.
bool decodePngOrJpeg(const std::uint8_t* bytes, std::size_t size, int channels, DecodedImage* out,
                     std::string* why);

// Reads and decodes a PNG or JPEG file (see decodePngOrJpeg); false with the reason in *why.
bool readPngOrJpegFile(const std::string& path, int channels, DecodedImage* out, std::string* why);

// An 8-bit PNG of `pixels` (row 0 at the top) in memory; empty when the sizes do not match the
// pixels or stb cannot encode (out of memory).
std::vector<std::uint8_t> encodePng(int width, int height, int channels,
                                    const std::vector<std::uint8_t>& pixels);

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

}  // namespace skin
