// A scene mesh as the passes draw it: interleaved in MeshBuffer's layout, with the defaults the
// shaders expect where the mesh has no data (normal +z, tangent +x, UVs 0).
#pragma once

#include "gl/mesh_buffer.hpp"
#include "scene/scene.hpp"

namespace skin {

MeshBuffer uploadMesh(const Mesh& mesh);

}  // namespace skin
