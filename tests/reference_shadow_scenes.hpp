// Shadow scenes for the reference renderer's tests. Shadow rays ignore back faces, so a
// genuine occluder is a closed body (or a surface whose front faces the receiver).
#pragma once

#include <cmath>

#include "reference_test_scenes.hpp"
#include "scene/scene.hpp"

namespace skin::test {

// A closed box (12 triangles, counter-clockwise seen from outside) spanning [lo, hi].
inline Mesh makeBoxMesh(const glm::vec3& lo, const glm::vec3& hi) {
  Mesh mesh;
  mesh.name = "box";
  // Each face: 4 corners counter-clockwise seen from outside, its outward normal.
  const auto face = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 n) {
    const auto first = static_cast<std::uint32_t>(mesh.positions.size());
    for (const glm::vec3& p : {a, b, c, d}) {
      mesh.positions.push_back(p);
      mesh.normals.push_back(n);
      mesh.uv0.push_back({0.0f, 0.0f});
    }
    mesh.indices.insert(mesh.indices.end(),
                        {first, first + 1, first + 2, first, first + 2, first + 3});
  };
  const float x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
  face({x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, {0, 0, 1});
  face({x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}, {0, 0, -1});
  face({x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}, {1, 0, 0});
  face({x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}, {-1, 0, 0});
  face({x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, {0, 1, 0});
  face({x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, {0, -1, 0});
  return mesh;
}

// A 120 mm skin plane (z = 0, facing +z, albedo 1, no specular) lit by one shadow-casting
// light at 45 degrees from +x (N.L = cos 45), with a closed slab (x in [40, 100] mm, z in
// [39, 40] mm) whose top-left edge throws a straight shadow edge onto the plane at x = 0: lit
// for x < 0, in shadow for x > 0, all along y. A camera 150 mm above the origin looking down
// sees x in [-15, 15] mm across `width` pixels (row 0 at +y), and not the slab.
inline Scene halfShadowedPlaneScene(int width, int height) {
  Scene scene;
  SceneObject plane;
  plane.mesh = makePlaneMesh(0.12f, 12);
  plane.material.specular_intensity = 0.0f;
  SceneObject slab;
  slab.mesh = makeBoxMesh({0.04f, -0.08f, 0.039f}, {0.1f, 0.08f, 0.04f});
  slab.role = MeshRole::kOpaque;
  scene.objects = {plane, slab};
  DirectionalLight light;
  light.direction = glm::normalize(glm::vec3(1.0f, 0.0f, 1.0f));
  light.casts_shadow = true;
  scene.lights = {light};
  scene.camera.position = {0.0f, 0.0f, 0.15f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.up = {0.0f, 1.0f, 0.0f};
  // tan(horizontal half-angle) = 15 / 150 mm.
  const double tan_half_vertical = 0.1 * height / width;
  scene.camera.vertical_fov_deg =
      static_cast<float>(2.0 * std::atan(tan_half_vertical) * 180.0 / 3.14159265358979323846);
  return scene;
}

// The plane's x (mm) at pixel column `x` of halfShadowedPlaneScene's camera.
inline double halfShadowedPlaneXmm(int x, int width) {
  return ((x + 0.5) / width * 2.0 - 1.0) * 15.0;
}

}  // namespace skin::test
