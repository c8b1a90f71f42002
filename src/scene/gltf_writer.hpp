// skin::Scene → .glb (tinygltf's writer), the inverse of gltf_loader: meshes, node
// transforms, materials with their images embedded as PNG in the BIN chunk, and the skin
// roles in material extras, so that a written scene loads back the same.
//
// What glTF has no place for goes into extras the loader reads back:
//   material extras: skin_role, skin_specular_intensity, skin_specular_texture,
//                    skin_kernel_size_texture
//   scene extras:    skin_lights: [{direction, color, intensity, casts_shadow}]
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace skin {

struct GlbWriteOptions {
  // The camera is written when the scene's camera came from a file or when this is set;
  // otherwise the loaded scene frames its bounds, as the original would have.
  bool write_camera = false;
};

// Both throw std::runtime_error with one line naming the file (or "glb") on failure.
std::vector<std::uint8_t> encodeGlb(const Scene& scene, const GlbWriteOptions& options = {});
void writeGlb(const Scene& scene, const std::string& path, const GlbWriteOptions& options = {});

}  // namespace skin
