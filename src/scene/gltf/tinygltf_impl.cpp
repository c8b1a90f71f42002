// The implementation units of the header-only image code the loader uses. tinygltf itself is
// Debian's shared library (libtinygltf), so no TINYGLTF_IMPLEMENTATION here; stb_image is
// compiled with internal linkage: tinygltf's shared library does not export its copy, and a
// private one cannot collide with another library's. image_decode.hpp is its only way out.
#include "scene/gltf/image_decode.hpp"

#include <cstddef>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO
#define STBI_ONLY_PNG  // the two formats glTF 2.0 allows
#define STBI_ONLY_JPEG
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace skin::gltf {

bool stbImageInfo(const unsigned char* bytes, int size, int* width, int* height, int* channels) {
  return stbi_info_from_memory(bytes, size, width, height, channels) != 0;
}

bool stbImageDecode(const unsigned char* bytes, int size, Image* out) {
  int w = 0, h = 0, comp = 0;
  unsigned char* pixels = stbi_load_from_memory(bytes, size, &w, &h, &comp, 0);
  if (!pixels) return false;
  out->width = w;
  out->height = h;
  out->channels = comp;
  out->pixels.assign(pixels, pixels + static_cast<std::size_t>(w) * h * comp);
  stbi_image_free(pixels);
  return true;
}

const char* stbImageFailureReason() {
  return stbi_failure_reason();
}

}  // namespace skin::gltf
