// What the passes draw, prepared by the renderer from the scene and the frame plan. Matrices
// are computed on the CPU in double precision and handed over in the head's frame (world
// orientation, origin at the head's centre), so the GPU never sees large world coordinates.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "gl/mesh_buffer.hpp"
#include "gl/texture.hpp"
#include "scene/scene.hpp"

namespace skin {

// The most lights a frame shades. GLSL sizes its light arrays by MAX_LIGHTS (lighting.glsl),
// which the passes define from this constant (maxLightsDefine()), so the two cannot drift: a
// program built without the define fails to compile.
inline constexpr int kMaxLights = 4;
inline std::string maxLightsDefine() {
  return "MAX_LIGHTS " + std::to_string(kMaxLights);
}

// The defines of a pass that writes the light map: `defines` plus LIGHT_MAP_HALF_FLOAT when the
// light map is RGBA16F (fp16_store.glsl then rounds every store to the nearest half).
inline std::vector<std::string> lightMapStoreDefines(bool half_float_target,
                                                     std::vector<std::string> defines = {}) {
  if (half_float_target) defines.push_back("LIGHT_MAP_HALF_FLOAT 1");
  return defines;
}

// Fixed texture units: GL forbids two sampler types on one unit, so every sampler of every
// program has a unit of its own.
namespace unit {
inline constexpr int kAlbedo = 0;
inline constexpr int kNormalMap = 1;
inline constexpr int kSpecularMap = 2;
inline constexpr int kLightMap = 3;
inline constexpr int kShadowMap = 4;
inline constexpr int kKernelSize = 5;
inline constexpr int kStretch = 6;
inline constexpr int kSource = 7;
inline constexpr int kHairOpacity = 8;
inline constexpr int kPreintegratedLut = 9;
inline constexpr int kStageSum = 10;
inline constexpr int kOcclusion = 11;
}  // namespace unit

struct MaterialTextures {
  const Texture2D* albedo = nullptr;
  const Texture2D* normal_map = nullptr;
  const Texture2D* specular_map = nullptr;
  // glTF occlusionTexture (red channel, linear): scales the ambient term only, by
  // 1 + occlusion_strength * (sample - 1), as glTF defines it.
  const Texture2D* occlusion_map = nullptr;
  float occlusion_strength = 1.0f;
  glm::vec4 base_color{1.0f};
  float normal_scale = 1.0f;
  float roughness = 0.35f;
  float specular_intensity = 0.18f;
  float alpha_cutoff = 0.0f;  // opaque draws discard below it (alpha-masked cards)
};

struct MeshDraw {
  const MeshBuffer* mesh = nullptr;
  glm::mat4 object_to_head{1.0f};
  glm::mat3 normal_matrix{1.0f};
  glm::mat4 object_to_shadow{1.0f};      // to shadow-map texture space [0,1]^3
  glm::mat4 object_to_light_clip{1.0f};  // for rendering the shadow map
  glm::mat4 object_to_clip{1.0f};        // camera
  float shadow_normal_offset = 0.0f;     // object units
  MaterialTextures material;
  MeshRole role = MeshRole::kSkin;
  bool use_light_map = false;  // final pass: diffuse from the light map, else direct Lambert
  // Culled texture-space passes: only these triangles can hold texels the mask keeps (null:
  // all of the mesh).
  const TriangleSubset* facing_triangles = nullptr;
  // Culled frames: triangles whose texels the cull pass keeps whatever their facing (thin,
  // translucent skin, see render/view_culling.hpp). Null or empty: none.
  const TriangleSubset* never_culled_triangles = nullptr;
};

struct Lighting {
  int count = 0;
  glm::vec3 direction[kMaxLights];  // head frame (= world orientation), towards the light
  glm::vec3 radiance[kMaxLights];   // colour * intensity
  int shadow_light = -1;
  // Sky/ground light from all around, unshadowed, added wherever the lights are evaluated;
  // `up` in the head frame (= world orientation), unit length. Zero: directional lights only.
  AmbientLight ambient;
  const DepthTarget* shadow_map = nullptr;
  bool hair_shadow = false;  // the shadow map's colour attachment holds hair opacity
};

}  // namespace skin

namespace skin {
class Program;
// Uniforms every lit pass shares (light arrays, the shadow map) and every mesh pass shares.
}  // namespace skin
