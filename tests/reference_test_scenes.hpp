// Small analytic meshes for the reference renderer's tests.
#pragma once

#include <cmath>

#include "scene/scene.hpp"

namespace skin::test {

// Latitude-longitude sphere about the origin, outward normals, counter-clockwise from outside.
inline Mesh makeSphereMesh(float radius_m, int rings, int segments) {
  Mesh mesh;
  mesh.name = "sphere";
  const float pi = 3.14159265358979f;
  for (int r = 0; r <= rings; ++r) {
    const float theta = pi * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * pi * s / segments;
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                        -std::sin(theta) * std::sin(phi));
      mesh.positions.push_back(radius_m * n);
      mesh.normals.push_back(n);
      mesh.uv0.push_back({static_cast<float>(s) / segments, static_cast<float>(r) / rings});
    }
  }
  const auto at = [&](int r, int s) { return static_cast<std::uint32_t>(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      if (r > 0) mesh.indices.insert(mesh.indices.end(), {at(r, s), at(r + 1, s), at(r, s + 1)});
      if (r + 1 < rings) {
        mesh.indices.insert(mesh.indices.end(), {at(r, s + 1), at(r + 1, s), at(r + 1, s + 1)});
      }
    }
  }
  return mesh;
}

// A square in the z = z_m plane, centred on (cx, cy), facing +z, cut into n x n quads.
inline Mesh makePlaneMesh(float size_m, int n, float z_m = 0.0f, float cx = 0.0f, float cy = 0.0f) {
  Mesh mesh;
  mesh.name = "plane";
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const float u = static_cast<float>(i) / n, v = static_cast<float>(j) / n;
      mesh.positions.push_back({cx + (u - 0.5f) * size_m, cy + (v - 0.5f) * size_m, z_m});
      mesh.normals.push_back({0.0f, 0.0f, 1.0f});
      mesh.uv0.push_back({u, 1.0f - v});
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return mesh;
}

}  // namespace skin::test
