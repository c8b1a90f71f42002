// Accessor decoding and glTF meshes → skin::Mesh: every accessor is bounds-checked against
// its buffer view and buffer, read component by component (normalized, quantized and sparse
// accessors included) and checked finite; indices are checked against the vertex count.
#pragma once

#include <vector>

#include "scene/gltf/load_context.hpp"
#include "scene/scene.hpp"

namespace skin::gltf {

// One TRIANGLES primitive of a glTF mesh, with what the later fix-ups need to name it.
struct PrimitiveMesh {
  Mesh mesh;
  int material = -1;
  int mesh_index = 0;
  int primitive_index = 0;
  int uv_accessor[2] = {-1, -1};
  bool had_normals = false;
};

// The TRIANGLES primitives of mesh `mesh_index` (a valid index); other modes are skipped with a
// warning, zero-area triangles dropped with one.
std::vector<PrimitiveMesh> convertMesh(LoadContext& ctx, int mesh_index);

}  // namespace skin::gltf
