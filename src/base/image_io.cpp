#include "base/image_io.hpp"

// Private copy of the implementation: tinygltf's shared library carries its own, and static
// linkage keeps the two from clashing.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace skin {

void writePng(const std::string& path, int width, int height, int channels,
              const std::vector<std::uint8_t>& pixels) {
  // Encode in memory, then write with every error checked: stb's own file writer ignores
  // fwrite failures, which on a full disk would rename a truncated PNG into place.
  std::vector<std::uint8_t> encoded;
  const auto append = [](void* context, void* data, int size) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(context);
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    out->insert(out->end(), bytes, bytes + size);
  };
  if (!stbi_write_png_to_func(append, &encoded, width, height, channels, pixels.data(),
                              width * channels)) {
    throw std::runtime_error(path + ": cannot encode PNG");
  }
  const std::string temporary = path + ".tmp";
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file) throw std::runtime_error(path + ": cannot write PNG (" + std::strerror(errno) + ")");
  const bool written = std::fwrite(encoded.data(), 1, encoded.size(), file) == encoded.size();
  const int write_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot write PNG (" +
                             std::strerror(written ? errno : write_errno) + ")");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot rename the written PNG into place (" + why + ")");
  }
}

float toneMap(float x) {
  const float over = std::max(x - 0.8f, 0.0f);
  return std::min(x, 0.8f) + 0.2f * (1.0f - std::exp(-over / 0.2f));
}

float srgbEncode(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

float srgbDecode(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

std::vector<std::uint8_t> linearToDisplayRgba8(const std::vector<float>& rgba, float scale) {
  std::vector<std::uint8_t> out(rgba.size());
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    for (int c = 0; c < 3; ++c) {
      const float v = srgbEncode(toneMap(rgba[i + c] * scale));
      out[i + c] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
    }
    out[i + 3] = 255;
  }
  return out;
}

}  // namespace skin
