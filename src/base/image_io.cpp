#include "base/image_io.hpp"

// The project's only copies of stb_image and stb_image_write, with internal linkage: tinygltf's
// shared library carries its own, and static functions keep the two from clashing. Reading is
// PNG and JPEG only (what glTF 2.0 allows) and from memory only: files are read here, so a
// failed read names errno, not "can't fopen".
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include <stb_image.h>
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>
#pragma GCC diagnostic pop

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "base/atomic_file.hpp"

namespace skin {

bool readPngOrJpegHeader(const std::uint8_t* bytes, std::size_t size, ImageHeader* header,
                         std::string* why) {
  if (size > static_cast<std::size_t>(INT_MAX)) {
    *why = "over 2 GiB";
    return false;
  }
  ImageHeader read;
  if (!stbi_info_from_memory(bytes, static_cast<int>(size), &read.width, &read.height,
                             &read.channels)) {
    *why = stbi_failure_reason();
    return false;
  }
  *header = read;
  return true;
}

bool decodePngOrJpeg(const std::uint8_t* bytes, std::size_t size, int channels, DecodedImage* out,
                     std::string* why) {
  if (channels < 0 || channels > 4) {
    *why = "cannot convert to " + std::to_string(channels) + " channels";
    return false;
  }
  if (size > static_cast<std::size_t>(INT_MAX)) {
    *why = "over 2 GiB";
    return false;
  }
  int width = 0, height = 0, file_channels = 0;
  stbi_uc* pixels = stbi_load_from_memory(bytes, static_cast<int>(size), &width, &height,
                                          &file_channels, channels);
  if (!pixels) {
    *why = stbi_failure_reason();
    return false;
  }
  const int kept = channels == 0 ? file_channels : channels;
  out->width = width;
  out->height = height;
  out->channels = kept;
  out->pixels.assign(pixels, pixels + static_cast<std::size_t>(width) * height * kept);
  stbi_image_free(pixels);
  return true;
}

bool readPngOrJpegFile(const std::string& path, int channels, DecodedImage* out, std::string* why) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) {
    *why = std::strerror(errno);
    return false;
  }
  std::vector<std::uint8_t> bytes;
  std::uint8_t chunk[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(chunk, 1, sizeof chunk, file)) > 0)
    bytes.insert(bytes.end(), chunk, chunk + n);
  const bool read_failed = std::ferror(file) != 0;
  const int read_errno = errno;
  std::fclose(file);
  if (read_failed) {
    *why = std::strerror(read_errno);
    return false;
  }
  return decodePngOrJpeg(bytes.data(), bytes.size(), channels, out, why);
}

std::vector<std::uint8_t> encodePng(int width, int height, int channels,
                                    const std::vector<std::uint8_t>& pixels) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4 ||
      pixels.size() != static_cast<std::size_t>(width) * height * channels) {
    return {};
  }
  std::vector<std::uint8_t> encoded;
  const auto append = [](void* context, void* data, int size) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(context);
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    out->insert(out->end(), bytes, bytes + size);
  };
  if (!stbi_write_png_to_func(append, &encoded, width, height, channels, pixels.data(),
                              width * channels)) {
    return {};
  }
  return encoded;
}

void writePng(const std::string& path, int width, int height, int channels,
              const std::vector<std::uint8_t>& pixels) {
  // Encode in memory, then write with every error checked: stb's own file writer ignores
  // fwrite failures, which on a full disk would rename a truncated PNG into place.
  const std::vector<std::uint8_t> encoded = encodePng(width, height, channels, pixels);
  if (encoded.empty()) throw std::runtime_error(path + ": cannot encode PNG");
  const AtomicWriteResult written =
      writeBytesAtomically(path, encoded.data(), encoded.size(), path + ".tmp");
  if (written.failed_step == AtomicWriteResult::Step::kRename) {
    throw std::runtime_error(path + ": cannot rename the written PNG into place (" +
                             std::strerror(written.error_number) + ")");
  }
  if (!written.ok()) {
    throw std::runtime_error(path + ": cannot write PNG (" + std::strerror(written.error_number) +
                             ")");
  }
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
