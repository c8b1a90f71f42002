// The reference renderer's BVH must answer exactly what testing every triangle answers.
#include <gtest/gtest.h>

#include <cmath>

#include <random>

#include "reference/bvh.hpp"

namespace skin {
namespace {

struct BruteForce {
  const std::vector<BvhTriangle>& triangles;
  std::optional<RayHit> closest(const Ray& ray, bool cull) const {
    std::optional<RayHit> best;
    Ray r = ray;
    for (std::uint32_t i = 0; i < triangles.size(); ++i) {
      double t, u, v;
      if (intersectTriangle(r, triangles[i], cull, &t, &u, &v)) {
        best = RayHit{t, u, v, i};
        r.t_max = t;
      }
    }
    return best;
  }
};

std::vector<BvhTriangle> randomTriangles(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> pos(-1.0, 1.0), size(-0.15, 0.15);
  std::vector<BvhTriangle> triangles;
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 c(pos(rng), pos(rng), pos(rng));
    triangles.push_back({c + glm::dvec3(size(rng), size(rng), size(rng)),
                         c + glm::dvec3(size(rng), size(rng), size(rng)),
                         c + glm::dvec3(size(rng), size(rng), size(rng))});
  }
  return triangles;
}

Ray randomRay(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-1.5, 1.5);
  std::normal_distribution<double> dir;
  Ray ray;
  ray.origin = glm::dvec3(pos(rng), pos(rng), pos(rng));
  ray.direction = glm::normalize(glm::dvec3(dir(rng), dir(rng), dir(rng)));
  ray.t_max = std::uniform_real_distribution<double>(0.5, 4.0)(rng);
  return ray;
}

TEST(Bvh, ClosestHitsAgreeWithBruteForceOnRandomRays) {
  std::mt19937 rng(7);
  const std::vector<BvhTriangle> triangles = randomTriangles(rng, 500);
  const TriangleBvh bvh(triangles);
  const BruteForce brute{triangles};
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const Ray ray = randomRay(rng);
    for (bool cull : {false, true}) {
      const std::optional<RayHit> expected = brute.closest(ray, cull);
      const std::optional<RayHit> got = bvh.closestHit(ray, cull);
      ASSERT_EQ(expected.has_value(), got.has_value()) << "ray " << i << " cull " << cull;
      if (!expected) continue;
      ++hits;
      EXPECT_DOUBLE_EQ(expected->t, got->t);
      EXPECT_EQ(expected->triangle, got->triangle);
      EXPECT_DOUBLE_EQ(expected->u, got->u);
      EXPECT_DOUBLE_EQ(expected->v, got->v);
    }
  }
  EXPECT_GT(hits, 500);  // the rays do exercise the tree
}

TEST(Bvh, OcclusionAgreesWithBruteForce) {
  std::mt19937 rng(11);
  const std::vector<BvhTriangle> triangles = randomTriangles(rng, 300);
  const TriangleBvh bvh(triangles);
  const BruteForce brute{triangles};
  int blocked = 0;
  for (int i = 0; i < 4000; ++i) {
    const Ray ray = randomRay(rng);
    const bool expected = brute.closest(ray, false).has_value();
    EXPECT_EQ(expected, bvh.occluded(ray)) << "ray " << i;
    blocked += expected;
  }
  EXPECT_GT(blocked, 200);
  EXPECT_LT(blocked, 3500);
}

TEST(Bvh, BackFaceCullingKeepsOnlyCounterClockwiseFronts) {
  // Seen from +z, (0,0)-(1,0)-(0,1) is counter-clockwise: its front faces +z.
  const std::vector<BvhTriangle> triangles = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  const TriangleBvh bvh(triangles);
  Ray from_front{{0.2, 0.2, 1.0}, {0, 0, -1}};
  Ray from_back{{0.2, 0.2, -1.0}, {0, 0, 1}};
  EXPECT_TRUE(bvh.closestHit(from_front, true).has_value());
  EXPECT_FALSE(bvh.closestHit(from_back, true).has_value());
  EXPECT_TRUE(bvh.closestHit(from_back, false).has_value());
  EXPECT_NEAR(bvh.closestHit(from_front, true)->t, 1.0, 1e-15);
}

TEST(Bvh, OcclusionCanSkipOneTriangleAndBackFaces) {
  // Two parallel triangles facing +z at z = 0 and z = 1; a ray from below going up sees both
  // from behind, a ray from above going down sees both from the front.
  const std::vector<BvhTriangle> triangles = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                              {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}};
  const TriangleBvh bvh(triangles);
  const Ray up{{0.2, 0.2, -1.0}, {0, 0, 1}};
  const Ray down{{0.2, 0.2, 2.0}, {0, 0, -1}};
  EXPECT_TRUE(bvh.occluded(up));
  EXPECT_FALSE(bvh.occluded(up, true));  // both are back faces along it
  EXPECT_TRUE(bvh.occluded(down, true));
  EXPECT_TRUE(bvh.occluded(down, true, 0));  // the other one still blocks
  EXPECT_TRUE(bvh.occluded(down, true, 1));
  Ray short_down = down;
  short_down.t_max = 1.5;  // reaches z = 0.5: only triangle 1 lies on it
  EXPECT_TRUE(bvh.occluded(short_down, true, 0));
  EXPECT_FALSE(bvh.occluded(short_down, true, 1));
  EXPECT_FALSE(bvh.occluded(short_down, false, 1));
}

TEST(Bvh, CoincidentTrianglesAndEmptyTreesAreHandled) {
  // Every centroid at one point: no split separates them, the tree must still be correct.
  std::vector<BvhTriangle> same(1000, BvhTriangle{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  same[999] = {{0, 0, 0.5}, {1, 0, 0.5}, {0, 1, 0.5}};  // one nearer copy, same centroid x-y
  const TriangleBvh bvh(same);
  const std::optional<RayHit> hit = bvh.closestHit({{0.2, 0.2, 1.0}, {0, 0, -1}});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->triangle, 999u);
  EXPECT_NEAR(hit->t, 0.5, 1e-15);

  const TriangleBvh empty(std::vector<BvhTriangle>{});
  EXPECT_FALSE(empty.closestHit({{0, 0, 1}, {0, 0, -1}}).has_value());
  EXPECT_FALSE(empty.occluded({{0, 0, 1}, {0, 0, -1}}));
}

TEST(Bvh, RaysAlongAxesWithZeroDirectionComponents) {
  // Direction components of exactly 0 give infinite inverse directions in the slab test.
  const std::vector<BvhTriangle> triangles = {{{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}}};
  const TriangleBvh bvh(triangles);
  EXPECT_TRUE(bvh.occluded({{0, 0, 2}, {0, 0, -1}}));
  EXPECT_FALSE(bvh.occluded({{0, 0, 2}, {1, 0, 0}}));
  EXPECT_FALSE(bvh.occluded({{-1, -1, 2}, {0, 0, 1}}));
}

TEST(Bvh, NegativeZeroDirectionsFromABoxFaceStillHit) {
  // -0 components give -inf inverse directions; with the origin on a node's face the old slab
  // test computed -inf for both bounds and missed (found tracing builtin:slab straight down).
  const std::vector<BvhTriangle> triangles = {{{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}},
                                              {{-1, 1, 0}, {1, 1, 0}, {0, 1, 0.5}}};
  const TriangleBvh bvh(triangles);
  const glm::dvec3 down = -glm::dvec3(0.0, 0.0, 1.0);  // (-0, -0, -1)
  ASSERT_TRUE(std::signbit(down.x));
  EXPECT_TRUE(bvh.occluded({{0.0, -1.0, 0.01}, down}));  // origin on the box's y = -1 face
  EXPECT_TRUE(bvh.occluded({{0.5, -1.0 + 1e-9, 0.01}, down}));
  EXPECT_FALSE(bvh.occluded({{0.0, -1.0 - 1e-9, 0.01}, down}));
}

}  // namespace
}  // namespace skin
