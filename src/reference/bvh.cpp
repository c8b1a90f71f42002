#include "reference/bvh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace skin {
namespace {

constexpr int kBins = 16;
constexpr std::uint32_t kMaxLeafTriangles = 4;
// Deeper than this every split is at the median, which bounds the depth (and the traversal
// stack) at kSahDepth + log2(triangles) whatever the geometry.
constexpr int kSahDepth = 48;
constexpr std::size_t kStackSize = 128;

double halfArea(const glm::dvec3& lo, const glm::dvec3& hi) {
  const glm::dvec3 d = glm::max(hi - lo, glm::dvec3(0.0));
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

// Slab test; the ray's inverse direction may hold infinities, which the comparisons handle.
bool hitsBox(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& origin,
             const glm::dvec3& inv_dir, double t_min, double t_max) {
  for (int axis = 0; axis < 3; ++axis) {
    if (std::isinf(inv_dir[axis])) {
      // The ray runs parallel to this pair of faces (a direction of +0 or -0): it is inside
      // the slab between them for every t, or never. Written out, not left to 0 · ±inf,
      // which is NaN on a face and -inf for both bounds when the direction is -0.
      if (origin[axis] < lo[axis] || origin[axis] > hi[axis]) return false;
      continue;
    }
    double t0 = (lo[axis] - origin[axis]) * inv_dir[axis];
    double t1 = (hi[axis] - origin[axis]) * inv_dir[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
    if (t_min > t_max) return false;
  }
  return true;
}

}  // namespace

bool intersectTriangle(const Ray& ray, const BvhTriangle& tri, bool cull_back_faces, double* t,
                       double* u, double* v) {
  const glm::dvec3 e1 = tri.b - tri.a;
  const glm::dvec3 e2 = tri.c - tri.a;
  const glm::dvec3 p = glm::cross(ray.direction, e2);
  const double det = glm::dot(e1, p);
  // det > 0: the ray sees the counter-clockwise (front) side.
  if (cull_back_faces ? !(det > 0.0) : !(std::abs(det) > 0.0)) return false;
  const double inv_det = 1.0 / det;
  const glm::dvec3 s = ray.origin - tri.a;
  const double bu = glm::dot(s, p) * inv_det;
  if (bu < 0.0 || bu > 1.0) return false;
  const glm::dvec3 q = glm::cross(s, e1);
  const double bv = glm::dot(ray.direction, q) * inv_det;
  if (bv < 0.0 || bu + bv > 1.0) return false;
  const double bt = glm::dot(e2, q) * inv_det;
  if (!(bt > ray.t_min && bt < ray.t_max)) return false;
  *t = bt;
  *u = bu;
  *v = bv;
  return true;
}

TriangleBvh::TriangleBvh(std::vector<BvhTriangle> triangles) {
  const std::size_t n = triangles.size();
  if (n == 0) return;
  std::vector<glm::dvec3> centroids(n), lo(n), hi(n);
  for (std::size_t i = 0; i < n; ++i) {
    const BvhTriangle& t = triangles[i];
    lo[i] = glm::min(t.a, glm::min(t.b, t.c));
    hi[i] = glm::max(t.a, glm::max(t.b, t.c));
    centroids[i] = (lo[i] + hi[i]) * 0.5;
  }
  original_index_.resize(n);
  std::iota(original_index_.begin(), original_index_.end(), 0u);
  triangles_ = std::move(triangles);
  nodes_.reserve(2 * n / kMaxLeafTriangles + 1);
  build(0, static_cast<std::uint32_t>(n), 0, centroids, lo, hi);
  // Put the triangles in leaf order so a leaf reads consecutive memory.
  std::vector<BvhTriangle> ordered(n);
  for (std::size_t i = 0; i < n; ++i) ordered[i] = triangles_[original_index_[i]];
  triangles_ = std::move(ordered);
}

// Builds the subtree over original_index_[begin, end); returns its node index.
std::uint32_t TriangleBvh::build(std::uint32_t begin, std::uint32_t end, int depth,
                                 std::vector<glm::dvec3>& centroids, std::vector<glm::dvec3>& lo,
                                 std::vector<glm::dvec3>& hi) {
  const std::uint32_t node_index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  glm::dvec3 box_lo(std::numeric_limits<double>::infinity());
  glm::dvec3 box_hi(-std::numeric_limits<double>::infinity());
  glm::dvec3 c_lo = box_lo, c_hi = box_hi;
  for (std::uint32_t i = begin; i < end; ++i) {
    const std::uint32_t t = original_index_[i];
    box_lo = glm::min(box_lo, lo[t]);
    box_hi = glm::max(box_hi, hi[t]);
    c_lo = glm::min(c_lo, centroids[t]);
    c_hi = glm::max(c_hi, centroids[t]);
  }
  nodes_[node_index].min = box_lo;
  nodes_[node_index].max = box_hi;
  const std::uint32_t count = end - begin;
  const auto make_leaf = [&] {
    nodes_[node_index].first = begin;
    nodes_[node_index].count = count;
    return node_index;
  };
  if (count <= kMaxLeafTriangles) return make_leaf();

  // Binned SAH over the centroid bounds' longest axis.
  const glm::dvec3 extent = c_hi - c_lo;
  int axis = 0;
  if (extent.y > extent[axis]) axis = 1;
  if (extent.z > extent[axis]) axis = 2;
  if (!(extent[axis] > 0.0)) return make_leaf();  // all centroids coincide
  struct Bin {
    glm::dvec3 lo{std::numeric_limits<double>::infinity()};
    glm::dvec3 hi{-std::numeric_limits<double>::infinity()};
    std::uint32_t count = 0;
  };
  std::array<Bin, kBins> bins;
  const double scale = kBins / extent[axis];
  const auto bin_of = [&](std::uint32_t t) {
    return std::min(kBins - 1, static_cast<int>((centroids[t][axis] - c_lo[axis]) * scale));
  };
  for (std::uint32_t i = begin; i < end; ++i) {
    const std::uint32_t t = original_index_[i];
    Bin& b = bins[static_cast<std::size_t>(bin_of(t))];
    b.lo = glm::min(b.lo, lo[t]);
    b.hi = glm::max(b.hi, hi[t]);
    ++b.count;
  }
  std::array<double, kBins - 1> left_cost{};
  Bin acc;
  for (int i = 0; i < kBins - 1; ++i) {
    acc.lo = glm::min(acc.lo, bins[static_cast<std::size_t>(i)].lo);
    acc.hi = glm::max(acc.hi, bins[static_cast<std::size_t>(i)].hi);
    acc.count += bins[static_cast<std::size_t>(i)].count;
    left_cost[static_cast<std::size_t>(i)] = acc.count ? halfArea(acc.lo, acc.hi) * acc.count : 0;
  }
  acc = Bin{};
  double best_cost = std::numeric_limits<double>::infinity();
  int best_split = -1;
  for (int i = kBins - 1; i > 0; --i) {
    acc.lo = glm::min(acc.lo, bins[static_cast<std::size_t>(i)].lo);
    acc.hi = glm::max(acc.hi, bins[static_cast<std::size_t>(i)].hi);
    acc.count += bins[static_cast<std::size_t>(i)].count;
    const double cost = left_cost[static_cast<std::size_t>(i - 1)] +
                        (acc.count ? halfArea(acc.lo, acc.hi) * acc.count : 0.0);
    if (cost < best_cost) {
      best_cost = cost;
      best_split = i;
    }
  }
  // Leaf cost (intersect every triangle) against traversal + the split's expected cost.
  const double leaf_cost = halfArea(box_lo, box_hi) * count;
  if (count <= 2 * kMaxLeafTriangles && best_cost >= leaf_cost) return make_leaf();

  std::uint32_t* first = original_index_.data() + begin;
  std::uint32_t* last = original_index_.data() + end;
  std::uint32_t* mid = first;
  if (depth < kSahDepth) {
    mid = std::partition(first, last, [&](std::uint32_t t) { return bin_of(t) < best_split; });
  }
  if (mid == first || mid == last) {  // SAH could not separate (or too deep): the median
    mid = first + count / 2;
    std::nth_element(first, mid, last, [&](std::uint32_t x, std::uint32_t y) {
      return centroids[x][axis] < centroids[y][axis];
    });
  }
  const auto split = static_cast<std::uint32_t>(mid - original_index_.data());
  build(begin, split, depth + 1, centroids, lo, hi);
  const std::uint32_t right = build(split, end, depth + 1, centroids, lo, hi);
  nodes_[node_index].first = right;
  nodes_[node_index].count = 0;
  return node_index;
}

template <bool kAnyHit>
bool TriangleBvh::traverse(const Ray& ray, bool cull_back_faces, std::uint32_t skip_triangle,
                           RayHit* hit) const {
  if (nodes_.empty()) return false;
  const glm::dvec3 inv_dir = 1.0 / ray.direction;
  Ray r = ray;
  bool found = false;
  std::array<std::uint32_t, kStackSize> stack;
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!hitsBox(node.min, node.max, r.origin, inv_dir, r.t_min, r.t_max)) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        if (original_index_[i] == skip_triangle) continue;
        double t, u, v;
        if (!intersectTriangle(r, triangles_[i], cull_back_faces, &t, &u, &v)) continue;
        if (kAnyHit) return true;
        found = true;
        r.t_max = t;
        *hit = {t, u, v, original_index_[i]};
      }
      continue;
    }
    const std::uint32_t self = static_cast<std::uint32_t>(&node - nodes_.data());
    // Visit the child nearer along the ray first, so t_max shrinks sooner.
    std::uint32_t near_child = self + 1, far_child = node.first;
    const Node& a = nodes_[near_child];
    const Node& b = nodes_[far_child];
    const glm::dvec3 da = (a.min + a.max) * 0.5 - r.origin;
    const glm::dvec3 db = (b.min + b.max) * 0.5 - r.origin;
    if (glm::dot(da, ray.direction) > glm::dot(db, ray.direction)) std::swap(near_child, far_child);
    stack[top++] = far_child;
    stack[top++] = near_child;
  }
  return found;
}

std::optional<RayHit> TriangleBvh::closestHit(const Ray& ray, bool cull_back_faces) const {
  RayHit hit;
  if (!traverse<false>(ray, cull_back_faces, kNoTriangle, &hit)) return std::nullopt;
  return hit;
}

bool TriangleBvh::occluded(const Ray& ray, bool cull_back_faces,
                           std::uint32_t skip_triangle) const {
  RayHit unused;
  return traverse<true>(ray, cull_back_faces, skip_triangle, &unused);
}

}  // namespace skin
