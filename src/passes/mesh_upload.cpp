#include "passes/mesh_upload.hpp"

#include <vector>

namespace skin {

MeshBuffer uploadMesh(const Mesh& mesh) {
  const std::size_t n = mesh.vertexCount();
  std::vector<MeshVertex> vertices(n);
  const auto& light_map_uv = mesh.lightMapUv();
  for (std::size_t i = 0; i < n; ++i) {
    MeshVertex& v = vertices[i];
    v.position = mesh.positions[i];
    v.normal = i < mesh.normals.size() ? mesh.normals[i] : glm::vec3(0.0f, 0.0f, 1.0f);
    v.tangent = i < mesh.tangents.size() ? mesh.tangents[i] : glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
    v.uv0 = i < mesh.uv0.size() ? mesh.uv0[i] : glm::vec2(0.0f);
    v.light_map_uv = i < light_map_uv.size() ? light_map_uv[i] : glm::vec2(0.0f);
  }
  return MeshBuffer(vertices, mesh.indices, mesh.name);
}

}  // namespace skin
