// What the camera sees of the head, on the CPU: whether its bounding sphere is in the frustum,
// how far away it looks (for the LOD), which skin triangles can face the camera, which fraction
// of the light map's chart the cull mask will keep, and the dilation ring the cull pass always
// keeps. Plain values in, plain values out: no GL, so all of it is tested without a context.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.hpp"

namespace skin {

struct BoundingSphere {
  glm::dvec3 center{0.0};
  double radius_m = 0.0;
};

// The head is the skin (hair cards and eyes do not move its centre); a scene without skin is
// bounded by all of its objects. World space; radius at least 1 mm.
BoundingSphere headBoundingSphere(const Scene& scene);

// Frustum test of a sphere against the six planes of the clip volume of `view_projection`
// (Gribb & Hartmann): false only when the sphere lies wholly outside one of them.
bool sphereInFrustum(const glm::dmat4& view_projection, const glm::dvec3& center, double radius);

// How far away a head of radius `radius_m` seen through `vertical_fov_deg` from `distance_m`
// looks: the distance at which the reference head (radius 0.12 m, 30 degree lens) would have the
// same projected size. Board LOD thresholds are in these metres, so they mean the same for any
// head size and lens.
double equivalentDistance(double distance_m, double radius_m, double vertical_fov_deg);

// The head as this frame's camera sees it, in the head frame (the head's centre at the origin):
// the inputs of the frame plan's frustum culling and LOD.
struct HeadView {
  bool in_frustum = true;
  double equivalent_distance_m = 0.0;
};
HeadView viewOfHead(const glm::dmat4& head_view_projection, const glm::dvec3& camera_position_head,
                    double head_radius_m, double vertical_fov_deg);

// Where an object sits in the head frame (the head's centre at the origin, world orientation).
struct MeshPlacement {
  glm::mat4 object_to_head{1.0f};
  glm::mat3 normal_matrix{1.0f};  // object normals to head-frame normals (unnormalized)
};

// A texel is kept while dot(N, V) > -margin; a vertex is kept with this much more slack: a
// texel's normal and view vector are interpolations of its triangle's, so a triangle whose three
// vertices all face away by more than margin + slack holds no texel the cull mask keeps.
constexpr float kFacingSlack = 0.1f;

// The triangles of a mesh with a vertex that can face the camera, as index triples: the culled
// texture-space passes rasterize only those (the cull mask still decides per texel). Keeps its
// buffers between calls, so a frame allocates nothing once they have grown.
class FacingTriangleSelector {
 public:
  // Missing normals count as (0, 0, 1), as MeshBuffer uploads them; triangles that index past
  // the mesh are left out; vertices flagged in `thin` (thinVertices) always count as facing.
  // The result lives until the next call.
  const std::vector<std::uint32_t>& select(const Mesh& mesh, const MeshPlacement& placement,
                                           const glm::vec3& camera_position_head, float cull_margin,
                                           const std::vector<char>& thin = {});

 private:
  std::vector<char> vertex_facing_;
  // Per vertex, head frame: position, normal (unnormalized), unit direction to the camera.
  std::vector<glm::vec3> position_head_;
  std::vector<glm::vec3> normal_head_;
  std::vector<glm::vec3> to_camera_;
  std::vector<std::uint32_t> indices_;
};

// Thin, translucent skin (ears; kThinSkinKernelMultiplier in scene/scene.hpp) is never culled:
// its blur support wraps round a rim a millimetre or two in radius, so within the blur radius
// the normal turns further than any angle margin allows, and the visible side would lose the
// light that scatters in from the other. Its texels keep their place in the mask.
// Per vertex of `mesh`: 1 where the 8-bit kernel-size map (128 = 1x) at the vertex's light-map
// UV is at least kThinSkinKernelMultiplier. Empty when there is no map.
std::vector<char> thinVertices(const Mesh& mesh, const Image* kernel_size_map);
// The triangles (index triples) with a thin vertex: the cull pass keeps all their texels.
std::vector<std::uint32_t> thinTriangles(const Mesh& mesh, const std::vector<char>& thin);

// The fraction of the light map's chart texels the cull mask keeps, estimated from the skin
// triangles' UV areas and the facing of each triangle's centroid (FrameStats::texel_fraction).
class TexelFractionEstimate {
 public:
  // Adds the light-map chart triangles of `mesh`, which fraction() finds at
  // placements[placement].
  // Triangles with a vertex flagged in `thin` are always kept.
  void addMesh(const Mesh& mesh, std::size_t placement, const std::vector<char>& thin = {});
  // 0 when no chart area was added.
  double fraction(const std::vector<MeshPlacement>& placements,
                  const glm::vec3& camera_position_head, float cull_margin) const;
  double totalUvArea() const { return uv_area_total_; }

 private:
  struct UvTriangle {
    glm::vec3 normal_object;  // face normal (sum of the vertex normals when the mesh has them)
    glm::vec3 centroid_object;
    double uv_area;
    std::size_t placement;
    bool thin;
  };
  std::vector<UvTriangle> triangles_;
  double uv_area_total_ = 0.0;
};

// A run of texels x0..x1 (inclusive) on row y of a light map.
struct DilationRingSpan {
  int y, x0, x1;
};

// Which texels of a `size` x `size` light map a chart covers, row-major from v = 0: those whose
// alpha (coverage, as the stretch map stores it) is at least one half.
std::vector<bool> chartTexelsFromAlpha(const std::vector<std::uint8_t>& rgba8, int size);

// The gutter texels the first blur pass dilates into: not chart, but within Chebyshev distance
// `reach_texels` of a chart texel, as runs per row, for the cull pass to keep as static
// geometry. None when `reach_texels` <= 0.
std::vector<DilationRingSpan> dilationRingSpans(const std::vector<bool>& chart, int size,
                                                int reach_texels);

}  // namespace skin
