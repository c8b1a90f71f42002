// The scene as the GPU holds it: per object its mesh buffer, material textures and placement,
// uploaded once when the renderer is built, and the per-frame draws made from them.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "gl/mesh_buffer.hpp"
#include "gl/texture.hpp"
#include "passes/pass_inputs.hpp"
#include "passes/shadow_pass.hpp"
#include "scene/scene.hpp"

namespace skin {

// How far the shadow lookups move off the surface along its normal, in shadow texels: lit
// surfaces must not shadow themselves (acne) where the depth bias alone is not enough.
inline constexpr double kShadowNormalOffsetTexels = 1.5;

// Whether the object's mesh has UVs the texture-space passes can rasterize it at (a light-map
// unwrap).
inline bool hasLightMapUnwrap(const SceneObject& object) {
  return !object.mesh->lightMapUv().empty();
}

struct GpuObject {
  // Shared by every object instancing the same mesh data (SharedMesh::sharesDataWith).
  std::shared_ptr<const MeshBuffer> mesh;
  Texture2D albedo;
  Texture2D normal_map;
  Texture2D specular_map;
  Texture2D occlusion_map;
  Texture2D kernel_size_map;
  MeshRole role = MeshRole::kSkin;
  glm::dmat4 model{1.0};
  MaterialTextures material;  // points at the textures above
};

// The transforms every draw of one frame shares.
struct DrawTransforms {
  glm::dmat4 world_to_head{1.0};  // the head's centre to the origin
  glm::dmat4 head_to_clip{1.0};   // camera
  ShadowProjection shadow;
};

class GpuScene {
 public:
  // Uploads every object of `scene` in order; kernel-size maps only of skin with a light-map
  // unwrap and only when `kernel_size_maps` (the texture-space passes alone read them).
  GpuScene(const Scene& scene, bool kernel_size_maps);

  std::size_t size() const { return objects_.size(); }
  const GpuObject& object(std::size_t index) const { return *objects_[index]; }
  // The first unwrapped skin object's kernel-size map (the blur reads one); null when none.
  const Texture2D* kernelSizeMap() const { return kernel_size_map_; }

  // Object `index` drawn with `transforms`; `use_light_map` is honoured for skin only.
  MeshDraw draw(std::size_t index, const DrawTransforms& transforms, bool use_light_map) const;

 private:
  // Each object holds pointers into itself (its MaterialTextures), so it never moves.
  std::vector<std::unique_ptr<GpuObject>> objects_;
  const Texture2D* kernel_size_map_ = nullptr;
};

}  // namespace skin
