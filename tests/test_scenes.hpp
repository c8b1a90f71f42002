// Small scenes whose light maps and images can be predicted by hand.
#pragma once

#include "scene/scene.hpp"

namespace skin::test {

// A square in the plane z = `z`, side `side` metres centred on the origin, normal +z, UVs
// mapping [-side/2, side/2]^2 onto [uv_min, uv_max]^2 (u along +x, v along +y).
inline Mesh makeQuad(float side, float z, float uv_min = 0.0f, float uv_max = 1.0f) {
  Mesh mesh;
  mesh.name = "quad";
  const float h = side / 2;
  mesh.positions = {{-h, -h, z}, {h, -h, z}, {h, h, z}, {-h, h, z}};
  mesh.normals.assign(4, {0.0f, 0.0f, 1.0f});
  mesh.tangents.assign(4, {1.0f, 0.0f, 0.0f, 1.0f});
  mesh.uv0 = {{uv_min, uv_min}, {uv_max, uv_min}, {uv_max, uv_max}, {uv_min, uv_max}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

inline SceneObject skinObject(Mesh mesh) {
  SceneObject object;
  object.mesh = std::move(mesh);
  object.role = MeshRole::kSkin;
  return object;
}

inline DirectionalLight light(glm::vec3 towards_light, float intensity, bool shadow = false) {
  DirectionalLight l;
  l.direction = glm::normalize(towards_light);
  l.intensity = intensity;
  l.casts_shadow = shadow;
  return l;
}

// Texel (x, y) of an RGBA float image of width w.
inline const float* texel(const std::vector<float>& rgba, int w, int x, int y) {
  return &rgba[(static_cast<std::size_t>(y) * w + x) * 4];
}

}  // namespace skin::test
