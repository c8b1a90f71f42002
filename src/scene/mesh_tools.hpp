// Geometry helpers the loaders share: computed normals and tangents, and the checks that
// keep bad meshes away from the texture-space passes.
#pragma once

#include <cstddef>
#include <cstdint>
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

// Fits the UVs' bounding box into [0,1]², uniformly (the aspect is kept, so texel density
// stays even); a linear map, so it neither adds nor removes overlaps. Returns the bounds
// before the remap; nothing changes when they are empty or zero-sized.
struct UvRange {
  glm::vec2 min{0.0f};
  glm::vec2 max{0.0f};
};
UvRange remapUvsIntoUnitSquare(std::vector<glm::vec2>& uv);

// How much of a light-map unwrap is covered by more than one triangle: texel centres of a
// `grid`² raster of [0,1]² are tested against every triangle (either winding) with exact
// fixed-point edge functions, strictly inside, so triangles that share an edge never count
// twice. Overlapping texels mix the irradiance of the surfaces that share them.
struct UvOverlap {
  std::size_t covered_texels = 0;      // covered by at least one triangle
  std::size_t overlapping_texels = 0;  // covered by two or more
};
// Nothing when the check would test more than `max_tests` texel/triangle pairs (the cost
// is bounded, so a huge or heavily overlapping unwrap is reported as not checked).
std::optional<UvOverlap> measureUvOverlap(const std::vector<glm::vec2>& uv,
                                          const std::vector<std::uint32_t>& indices, int grid = 256,
                                          std::size_t max_tests = std::size_t{1} << 24);

// A camera on +Z of the bounds' centre, looking at it (up +Y), far enough that the bounding
// sphere fits both the vertical field of view and the horizontal one `aspect` gives;
// near and far planes bracket the sphere.
Camera frameBounds(const Bounds& bounds, float vertical_fov_deg, float aspect);

// Renormalises normals; returns false when one is zero or not finite (then recompute).
bool normalizeNormals(std::vector<glm::vec3>& normals);

Bounds localBounds(const Mesh& mesh);

}  // namespace skin
