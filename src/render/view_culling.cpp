#include "render/view_culling.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace skin {

BoundingSphere headBoundingSphere(const Scene& scene) {
  const bool has_skin = std::any_of(scene.objects.begin(), scene.objects.end(),
                                    [](const SceneObject& o) { return o.role == MeshRole::kSkin; });
  // In double: a head 100 km from the origin has float world coordinates only good to ~8 mm,
  // and the centre and radius place the shadow map's texels and the cull mask.
  glm::dvec3 lo(0.0), hi(0.0);
  bool first = true;
  for (const SceneObject& object : scene.objects) {
    if (has_skin && object.role != MeshRole::kSkin) continue;
    const glm::dmat4 model(object.model);
    for (const glm::vec3& p : object.mesh->positions) {
      const glm::dvec3 w = glm::dvec3(model * glm::dvec4(glm::dvec3(p), 1.0));
      lo = first ? w : glm::min(lo, w);
      hi = first ? w : glm::max(hi, w);
      first = false;
    }
  }
  return {0.5 * (lo + hi), std::max(0.5 * glm::length(hi - lo), 1e-3)};
}

bool sphereInFrustum(const glm::dmat4& view_projection, const glm::dvec3& center, double radius) {
  const glm::dmat4& m = view_projection;
  const glm::dvec4 row0(m[0][0], m[1][0], m[2][0], m[3][0]);
  const glm::dvec4 row1(m[0][1], m[1][1], m[2][1], m[3][1]);
  const glm::dvec4 row2(m[0][2], m[1][2], m[2][2], m[3][2]);
  const glm::dvec4 row3(m[0][3], m[1][3], m[2][3], m[3][3]);
  bool inside = true;
  for (const glm::dvec4& plane :
       {row3 + row0, row3 - row0, row3 + row1, row3 - row1, row3 + row2, row3 - row2}) {
    const double length = glm::length(glm::dvec3(plane));
    const double signed_distance = glm::dot(glm::dvec3(plane), center) + plane.w;
    if (length > 0.0 && signed_distance / length < -radius) inside = false;
  }
  return inside;
}

double equivalentDistance(double distance_m, double radius_m, double vertical_fov_deg) {
  constexpr double kReferenceRadius = 0.12;
  constexpr double kReferenceFovDeg = 30.0;
  const double t = std::tan(vertical_fov_deg * 0.5 * 3.14159265358979 / 180.0);
  const double t_ref = std::tan(kReferenceFovDeg * 0.5 * 3.14159265358979 / 180.0);
  const double projected = radius_m / std::max(distance_m * t, 1e-12);  // fraction of half-height
  return kReferenceRadius / std::max(projected * t_ref, 1e-12);
}

HeadView viewOfHead(const glm::dmat4& head_view_projection, const glm::dvec3& camera_position_head,
                    double head_radius_m, double vertical_fov_deg) {
  HeadView view;
  view.in_frustum = sphereInFrustum(head_view_projection, glm::dvec3(0.0), head_radius_m);
  view.equivalent_distance_m =
      equivalentDistance(glm::length(camera_position_head), head_radius_m, vertical_fov_deg);
  return view;
}

namespace {

// Whether the triangle's own plane (the side its vertex normals point to) faces the camera by
// more than `keep_above` at one of its corners: the cull pass keeps such texels (cull.frag), as
// the final pass shows a triangle by its plane even where its smooth normals face away.
// Positions, normals (unnormalized) and unit view directions are the head-frame ones select()
// computed per vertex.
bool planeCanFaceCamera(const std::vector<glm::vec3>& position_head,
                        const std::vector<glm::vec3>& normal_head,
                        const std::vector<glm::vec3>& to_camera, float keep_above,
                        const std::uint32_t (&corners)[3]) {
  const glm::vec3& p0 = position_head[corners[0]];
  glm::vec3 plane = glm::cross(position_head[corners[1]] - p0, position_head[corners[2]] - p0);
  const glm::vec3 normal_sum =
      normal_head[corners[0]] + normal_head[corners[1]] + normal_head[corners[2]];
  if (glm::dot(plane, normal_sum) < 0.0f) plane = -plane;
  const float length = glm::length(plane);
  if (!(length > 0.0f)) return false;  // degenerate: no texels
  for (std::uint32_t corner : corners) {
    if (glm::dot(plane / length, to_camera[corner]) > keep_above) return true;
  }
  return false;
}

}  // namespace

const std::vector<std::uint32_t>& FacingTriangleSelector::select(
    const Mesh& mesh, const MeshPlacement& placement, const glm::vec3& camera_position_head,
    float cull_margin, const std::vector<char>& thin) {
  const float keep_above = -cull_margin - kFacingSlack;
  const std::size_t n = mesh.positions.size();
  vertex_facing_.assign(n, 1);
  position_head_.resize(n);
  normal_head_.resize(n);
  to_camera_.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 normal = v < mesh.normals.size() ? mesh.normals[v] : glm::vec3(0, 0, 1);
    normal_head_[v] = placement.normal_matrix * normal;
    position_head_[v] = glm::vec3(placement.object_to_head * glm::vec4(mesh.positions[v], 1.0f));
    to_camera_[v] = glm::normalize(camera_position_head - position_head_[v]);
    const float cosine = glm::dot(glm::normalize(normal_head_[v]), to_camera_[v]);
    vertex_facing_[v] = !(cosine <= keep_above);  // NaN stays in: the texels decide
    if (v < thin.size() && thin[v]) vertex_facing_[v] = 1;
  }
  indices_.clear();
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t corners[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    if (corners[0] >= n || corners[1] >= n || corners[2] >= n) continue;  // never past the mesh
    if (vertex_facing_[corners[0]] || vertex_facing_[corners[1]] || vertex_facing_[corners[2]] ||
        planeCanFaceCamera(position_head_, normal_head_, to_camera_, keep_above, corners)) {
      indices_.insert(indices_.end(), std::begin(corners), std::end(corners));
    }
  }
  return indices_;
}

std::vector<char> thinVertices(const Mesh& mesh, const Image* kernel_size_map) {
  std::vector<char> thin;
  if (!kernel_size_map || kernel_size_map->empty() || kernel_size_map->width <= 0 ||
      kernel_size_map->height <= 0) {
    return thin;
  }
  const Image& map = *kernel_size_map;
  const auto& uv = mesh.lightMapUv();
  thin.assign(mesh.positions.size(), 0);
  for (std::size_t v = 0; v < thin.size() && v < uv.size(); ++v) {
    if (!std::isfinite(uv[v].x) || !std::isfinite(uv[v].y)) continue;
    const int x = std::clamp(static_cast<int>(uv[v].x * map.width), 0, map.width - 1);
    const int y = std::clamp(static_cast<int>(uv[v].y * map.height), 0, map.height - 1);
    thin[v] = map.at(x, y, 0) / 128.0f >= kThinSkinKernelMultiplier;
  }
  return thin;
}

std::vector<std::uint32_t> thinTriangles(const Mesh& mesh, const std::vector<char>& thin) {
  std::vector<std::uint32_t> indices;
  const std::size_t n = std::min(thin.size(), mesh.positions.size());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    if (a >= n || b >= n || c >= n) continue;
    if (thin[a] || thin[b] || thin[c]) indices.insert(indices.end(), {a, b, c});
  }
  return indices;
}

void TexelFractionEstimate::addMesh(const Mesh& mesh, std::size_t placement,
                                    const std::vector<char>& thin) {
  const auto& uv = mesh.lightMapUv();
  const bool has_normals = mesh.normals.size() == mesh.positions.size();
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    if (a >= uv.size() || b >= uv.size() || c >= uv.size()) continue;
    if (a >= mesh.positions.size() || b >= mesh.positions.size() || c >= mesh.positions.size()) {
      continue;
    }
    const glm::vec2 e1 = uv[b] - uv[a], e2 = uv[c] - uv[a];
    const double area =
        0.5 * std::abs(static_cast<double>(e1.x) * e2.y - static_cast<double>(e1.y) * e2.x);
    const glm::vec3 n = has_normals ? mesh.normals[a] + mesh.normals[b] + mesh.normals[c]
                                    : glm::cross(mesh.positions[b] - mesh.positions[a],
                                                 mesh.positions[c] - mesh.positions[a]);
    const bool is_thin = (a < thin.size() && thin[a]) || (b < thin.size() && thin[b]) ||
                         (c < thin.size() && thin[c]);
    triangles_.push_back({n, (mesh.positions[a] + mesh.positions[b] + mesh.positions[c]) / 3.0f,
                          area, placement, is_thin});
    uv_area_total_ += area;
  }
}

double TexelFractionEstimate::fraction(const std::vector<MeshPlacement>& placements,
                                       const glm::vec3& camera_position_head,
                                       float cull_margin) const {
  if (uv_area_total_ <= 0.0) return 0.0;
  double kept = 0.0;
  for (const UvTriangle& t : triangles_) {
    const MeshPlacement& placement = placements[t.placement];
    const glm::vec3 n = glm::normalize(placement.normal_matrix * t.normal_object);
    const glm::vec3 p = glm::vec3(placement.object_to_head * glm::vec4(t.centroid_object, 1.0f));
    const glm::vec3 v = glm::normalize(camera_position_head - p);
    if (t.thin || glm::dot(n, v) > -cull_margin) kept += t.uv_area;
  }
  return kept / uv_area_total_;
}

std::vector<bool> chartTexelsFromAlpha(const std::vector<std::uint8_t>& rgba8, int size) {
  std::vector<bool> chart(static_cast<std::size_t>(size) * size);
  for (std::size_t i = 0; i < chart.size() && i * 4 + 3 < rgba8.size(); ++i) {
    chart[i] = rgba8[i * 4 + 3] >= 128;
  }
  return chart;
}

std::vector<DilationRingSpan> dilationRingSpans(const std::vector<bool>& chart, int size,
                                                int reach_texels) {
  const int reach = reach_texels;
  auto is_chart = [&](int u, int v) { return chart[static_cast<std::size_t>(v) * size + u]; };
  std::vector<DilationRingSpan> spans;
  for (int y = 0; y < size && reach > 0; ++y) {
    int run_start = -1;
    for (int x = 0; x <= size; ++x) {
      bool ring = false;
      if (x < size && !is_chart(x, y)) {
        for (int dy = -reach; dy <= reach && !ring; ++dy) {
          for (int dx = -reach; dx <= reach && !ring; ++dx) {
            const int u = x + dx, v = y + dy;
            ring = u >= 0 && v >= 0 && u < size && v < size && is_chart(u, v);
          }
        }
      }
      if (ring && run_start < 0) run_start = x;
      if (!ring && run_start >= 0) {
        spans.push_back({y, run_start, x - 1});
        run_start = -1;
      }
    }
  }
  return spans;
}

}  // namespace skin
