// The loader's image decoder: a private stb_image (PNG and JPEG, the two formats glTF 2.0
// allows), compiled in tinygltf_impl.cpp. Callers check sizes before decoding (see
// pngChunksFit in file_io.hpp and LoadOptions::max_image_pixels).
#pragma once

#include "scene/scene.hpp"

namespace skin::gltf {

// Reads the header only: width, height and channel count. False when stb cannot.
bool stbImageInfo(const unsigned char* bytes, int size, int* width, int* height, int* channels);

// Decodes at 8 bits per channel, keeping the file's channel count. False when stb cannot.
bool stbImageDecode(const unsigned char* bytes, int size, Image* out);

// Why the last stbImageInfo or stbImageDecode call failed, in stb's words.
const char* stbImageFailureReason();

}  // namespace skin::gltf
