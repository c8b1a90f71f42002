// A bounding-volume hierarchy over triangles in double precision, for the reference renderer's
// primary and shadow rays. Binned surface-area heuristic (Wald 2007), leaves of a few
// triangles, Möller–Trumbore intersection.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

namespace skin {

struct Ray {
  glm::dvec3 origin{0.0};
  glm::dvec3 direction{0.0, 0.0, 1.0};  // need not be unit length; t is in its units
  double t_min = 0.0;
  double t_max = 1e300;
};

struct BvhTriangle {
  glm::dvec3 a, b, c;  // counter-clockwise seen from the front
};

struct RayHit {
  double t = 0.0;
  double u = 0.0;              // barycentric weight of b
  double v = 0.0;              // barycentric weight of c
  std::uint32_t triangle = 0;  // index in the list the hierarchy was built from
};

// Möller & Trumbore 1997. `cull_back_faces` rejects triangles whose front (counter-clockwise)
// side faces away from the ray origin, the way the GPU's back-face culling does.
bool intersectTriangle(const Ray& ray, const BvhTriangle& tri, bool cull_back_faces, double* t,
                       double* u, double* v);

class TriangleBvh {
 public:
  TriangleBvh() = default;
  explicit TriangleBvh(std::vector<BvhTriangle> triangles);

  static constexpr std::uint32_t kNoTriangle = 0xffffffffu;

  // The nearest hit with t in (t_min, t_max).
  std::optional<RayHit> closestHit(const Ray& ray, bool cull_back_faces = false) const;
  // Whether anything lies on the ray with t in (t_min, t_max), leaving out triangle
  // `skip_triangle` (an index in the list the hierarchy was built from) and, with
  // `cull_back_faces`, triangles whose front faces away from the ray's origin.
  bool occluded(const Ray& ray, bool cull_back_faces = false,
                std::uint32_t skip_triangle = kNoTriangle) const;

  std::size_t triangleCount() const { return triangles_.size(); }
  std::size_t nodeCount() const { return nodes_.size(); }

 private:
  struct Node {
    glm::dvec3 min, max;
    std::uint32_t first = 0;  // leaf: first triangle; inner: right child (left is this + 1)
    std::uint32_t count = 0;  // triangles in a leaf, 0 for an inner node
  };
  template <bool kAnyHit>
  bool traverse(const Ray& ray, bool cull_back_faces, std::uint32_t skip_triangle,
                RayHit* hit) const;
  std::uint32_t build(std::uint32_t begin, std::uint32_t end, int depth,
                      std::vector<glm::dvec3>& centroids, std::vector<glm::dvec3>& lo,
                      std::vector<glm::dvec3>& hi);

  std::vector<BvhTriangle> triangles_;  // in leaf order
  std::vector<std::uint32_t> original_index_;
  std::vector<Node> nodes_;
};

}  // namespace skin
