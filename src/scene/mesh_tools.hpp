// Geometry helpers the loaders share: computed normals and tangents, and the checks that
// keep bad meshes away from the texture-space passes.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "scene/scene.hpp"

namespace skin {

// Smooth per-vertex normals, each face normal weighted by the corner angle at the vertex
// (Thürmer & Wüthrich 1998), so a vertex's normal does not depend on how its fan is
// triangulated. Vertices at the same position (UV seams split them) are welded for the
// sum, so a seam does not show as a lighting crease.
void computeSmoothNormals(Mesh& mesh);

// Per-vertex tangents from `uv` (Lengyel 2001: per-triangle dP/du, dP/dv accumulated per
// vertex), Gram-Schmidt orthogonalised against the vertex normal, handedness in w so that
// bitangent = cross(normal, tangent.xyz) * w, as glTF defines it. Not MikkTSpace: Debian
// packages no MikkTSpace library, so the result matches MikkTSpace-baked normal maps only
// approximately (the two agree on smooth, well-parameterised meshes). Needs normals.
void computeTangents(Mesh& mesh, const std::vector<glm::vec2>& uv);

// Drops zero-area triangles and triangles with a repeated index. A triangle counts as zero
// area when |cross(e1, e2)| <= relative_eps * diagonal², so the test is independent of the
// units the mesh is authored in. Returns how many were dropped.
std::size_t removeDegenerateTriangles(Mesh& mesh, float relative_eps = 1e-10f);

// The first offending element, or nothing when all are fine.
std::optional<std::size_t> firstNonFinite(const std::vector<glm::vec2>& values);
std::optional<std::size_t> firstNonFinite(const std::vector<glm::vec3>& values);
std::optional<std::size_t> firstNonFinite(const std::vector<glm::vec4>& values);
std::optional<std::size_t> firstIndexOutOfRange(const Mesh& mesh);
// UVs must lie in [0,1] (within `tolerance`) where they address the light-map atlas.
std::optional<std::size_t> firstUvOutsideUnitSquare(const std::vector<glm::vec2>& uv,
                                                    float tolerance = 1e-4f);

// Renormalises normals; returns false when one is zero or not finite (then recompute).
bool normalizeNormals(std::vector<glm::vec3>& normals);

Bounds localBounds(const Mesh& mesh);

}  // namespace skin
