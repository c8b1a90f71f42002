// The CPU culling math behind a frame plan, without a GL context: frustum test of the head's
// bounding sphere, the LOD's equivalent distance, which triangles can face the camera, the
// texel-fraction estimate and the dilation ring the cull pass keeps.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

#include "render/view_culling.hpp"

namespace skin {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Camera at `eye` looking at `target`, 30 degree lens, square image, clip 0.1..10 m.
glm::dmat4 viewProjection(const glm::dvec3& eye, const glm::dvec3& target) {
  return glm::perspective(glm::radians(30.0), 1.0, 0.1, 10.0) *
         glm::lookAt(eye, target, glm::dvec3(0.0, 1.0, 0.0));
}

// A quad of side 2 * half at the origin with normal `normal` (all four vertices), UVs over the
// unit square.
Mesh quad(const glm::vec3& normal, float half = 0.05f) {
  const glm::vec3 n = glm::normalize(normal);
  const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 s = glm::normalize(glm::cross(helper, n)) * half;
  const glm::vec3 t = glm::cross(n, s);
  Mesh mesh;
  mesh.name = "quad";
  mesh.positions = {-s - t, s - t, s + t, -s + t};
  mesh.normals.assign(4, n);
  mesh.uv0 = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

// A unit cube with flat faces: four vertices and two triangles per face, in the order
// +x, -x, +y, -y, +z, -z.
Mesh cube() {
  Mesh mesh;
  mesh.name = "cube";
  const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::vec3& n : axes) {
    const Mesh face = quad(n, 0.5f);
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (const glm::vec3& p : face.positions) mesh.positions.push_back(p + 0.5f * n);
    mesh.normals.insert(mesh.normals.end(), 4, n);
    for (std::uint32_t i : face.indices) mesh.indices.push_back(base + i);
  }
  return mesh;
}

// A closed latitude-longitude sphere around the z axis: `rings` bands of equal polar angle,
// `segments` of equal azimuth, with the equirectangular unwrap u = phi / 2 pi, v = theta / pi,
// so every band holds the same UV area. Poles are duplicated per segment as usual.
Mesh uvSphere(int rings, int segments, float radius) {
  Mesh mesh;
  mesh.name = "sphere";
  for (int i = 0; i <= rings; ++i) {
    const double theta = kPi * i / rings;
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2.0 * kPi * j / segments;
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                        std::cos(theta));
      mesh.positions.push_back(radius * n);
      mesh.normals.push_back(n);
      mesh.uv0.emplace_back(static_cast<float>(j) / segments, static_cast<float>(i) / rings);
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (segments + 1) + j); };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return mesh;
}

// The triangles of `indices`, as sets of their vertex triples.
std::set<std::vector<std::uint32_t>> triangles(const std::vector<std::uint32_t>& indices) {
  std::set<std::vector<std::uint32_t>> result;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    result.insert({indices[t], indices[t + 1], indices[t + 2]});
  }
  return result;
}

// --- Frustum ---

TEST(ViewCullingHeadFrustum, SphereInFrontOfTheCameraIsKept) {
  const glm::dmat4 vp = viewProjection({0, 0, 2}, {0, 0, 0});
  EXPECT_TRUE(sphereInFrustum(vp, {0, 0, 0}, 0.12));
}

TEST(ViewCullingHeadFrustum, SphereBehindTheCameraIsCulled) {
  const glm::dmat4 vp = viewProjection({0, 0, 2}, {0, 0, 0});
  // 1 m behind the eye, well past the near plane's 0.1 m + radius.
  EXPECT_FALSE(sphereInFrustum(vp, {0, 0, 3}, 0.12));
  // The same sphere with the camera turned round is in front again.
  EXPECT_TRUE(sphereInFrustum(viewProjection({0, 0, 2}, {0, 0, 4}), {0, 0, 3}, 0.12));
}

TEST(ViewCullingHeadFrustum, SphereIsCulledOnlyWhenWhollyOutsideASidePlane) {
  // 2 m from the eye the right plane is at x = 2 tan 15deg; a point at x lies
  // (x - 2 tan 15deg) cos 15deg outside it, so a 0.12 m sphere goes at x > 2 tan 15 + 0.12 /
  // cos 15.
  const glm::dmat4 vp = viewProjection({0, 0, 2}, {0, 0, 0});
  const double t = std::tan(15.0 * kPi / 180.0);
  const double edge_x = 2.0 * t + 0.12 / std::cos(15.0 * kPi / 180.0);
  EXPECT_TRUE(sphereInFrustum(vp, {edge_x - 0.01, 0, 0}, 0.12));
  EXPECT_FALSE(sphereInFrustum(vp, {edge_x + 0.01, 0, 0}, 0.12));
  EXPECT_FALSE(sphereInFrustum(vp, {-(edge_x + 0.01), 0, 0}, 0.12));
  EXPECT_FALSE(sphereInFrustum(vp, {0, edge_x + 0.01, 0}, 0.12));
}

TEST(ViewCullingHeadFrustum, SpherePastTheFarPlaneIsCulled) {
  const glm::dmat4 vp = viewProjection({0, 0, 2}, {0, 0, 0});
  // Far plane at z = 2 - 10 = -8.
  EXPECT_TRUE(sphereInFrustum(vp, {0, 0, -8.1}, 0.12));
  EXPECT_FALSE(sphereInFrustum(vp, {0, 0, -8.13}, 0.12));
}

TEST(ViewCullingHeadFrustum, ViewOfHeadTestsTheHeadAtTheOrigin) {
  EXPECT_TRUE(viewOfHead(viewProjection({0, 0, 2}, {0, 0, 0}), {0, 0, 2}, 0.12, 30.0).in_frustum);
  EXPECT_FALSE(viewOfHead(viewProjection({0, 0, 2}, {0, 0, 4}), {0, 0, 2}, 0.12, 30.0).in_frustum);
}

// --- LOD view ---

TEST(ViewCullingEquivalentDistance, ReferenceHeadAtItsDistanceIsThatDistance) {
  // The reference head: radius 0.12 m through a 30 degree lens.
  for (double d : {0.5, 1.0, 2.0, 4.0}) {
    const glm::dmat4 vp = viewProjection({0, 0, d}, {0, 0, 0});
    EXPECT_NEAR(viewOfHead(vp, {0, 0, d}, 0.12, 30.0).equivalent_distance_m, d, 1e-9);
  }
  // Any direction: only the distance to the head's centre counts.
  EXPECT_NEAR(viewOfHead(glm::dmat4(1.0), {1.2, 1.6, 0.0}, 0.12, 30.0).equivalent_distance_m, 2.0,
              1e-9);
}

TEST(ViewCullingEquivalentDistance, ScalesInverselyWithProjectedSize) {
  const double base = equivalentDistance(2.0, 0.12, 30.0);
  // Twice the radius at the same distance: twice the projected size, half the distance.
  EXPECT_NEAR(equivalentDistance(2.0, 0.24, 30.0), base / 2.0, 1e-9);
  EXPECT_NEAR(equivalentDistance(2.0, 0.06, 30.0), base * 2.0, 1e-9);
  // A lens twice as wide (in tan of the half angle) makes the head look half as big.
  const double wide_deg = 2.0 * std::atan(2.0 * std::tan(15.0 * kPi / 180.0)) * 180.0 / kPi;
  EXPECT_NEAR(equivalentDistance(2.0, 0.12, wide_deg), base * 2.0, 1e-9);
}

// --- Facing triangles ---

TEST(ViewCullingFacingTriangles, CubeSeenFromFrontDropsOnlyTheBackFace) {
  const Mesh mesh = cube();
  FacingTriangleSelector selector;
  // Far along +z: every side face's vertices see the camera at ~90 degrees (kept), the back face
  // at 180 degrees (dropped).
  const auto kept = triangles(selector.select(mesh, {}, {0, 0, 1e4f}, 0.05f));
  const auto all = triangles(mesh.indices);
  const std::set<std::vector<std::uint32_t>> back = {{20, 21, 22}, {20, 22, 23}};  // the -z face
  std::set<std::vector<std::uint32_t>> expected;
  for (const auto& t : all) {
    if (!back.count(t)) expected.insert(t);
  }
  EXPECT_EQ(kept, expected);
}

TEST(ViewCullingFacingTriangles, PlacementTurnsTheBackFaceToTheCamera) {
  const Mesh mesh = cube();
  MeshPlacement turned;  // half a turn about y: the -z face now faces +z
  const glm::mat4 rotation = glm::rotate(glm::mat4(1.0f), static_cast<float>(kPi), {0, 1, 0});
  turned.object_to_head = rotation;
  turned.normal_matrix = glm::mat3(rotation);
  FacingTriangleSelector selector;
  const auto kept = triangles(selector.select(mesh, turned, {0, 0, 1e4f}, 0.05f));
  EXPECT_EQ(kept.size(), 10u);
  EXPECT_EQ(kept.count({16, 17, 18}), 0u);  // the +z face, now at the back
  EXPECT_EQ(kept.count({20, 21, 22}), 1u);
}

TEST(ViewCullingFacingTriangles, FacingAwayByMoreThanMarginAndSlackIsDropped) {
  // Normal at cos = -0.3 to the view: kept while margin + slack > 0.3.
  const Mesh mesh = quad({std::sqrt(1.0f - 0.09f), 0.0f, -0.3f});
  const glm::vec3 camera(0, 0, 1e5f);
  FacingTriangleSelector selector;
  EXPECT_EQ(selector.select(mesh, {}, camera, 0.3f - kFacingSlack + 0.05f).size(), 6u);
  EXPECT_EQ(selector.select(mesh, {}, camera, 0.3f - kFacingSlack - 0.05f).size(), 0u);
  EXPECT_EQ(selector.select(quad({0, 0, 1}), {}, camera, 0.0f).size(), 6u);
}

TEST(ViewCullingFacingTriangles, OneVertexThatCanFaceTheCameraKeepsItsTriangle) {
  // A curved triangle: its texels interpolate the vertex normals, so one vertex towards the
  // camera is enough to hold kept texels.
  Mesh mesh = quad({0, 0, 1});
  mesh.indices = {0, 1, 2};
  mesh.normals = {{0, 0, -1}, {0, 0, -1}, {0, 0, 1}, {0, 0, -1}};
  FacingTriangleSelector selector;
  EXPECT_EQ(selector.select(mesh, {}, {0, 0, 10}, 0.05f).size(), 3u);
  mesh.normals[2] = {0, 0, -1};
  EXPECT_EQ(selector.select(mesh, {}, {0, 0, 10}, 0.05f).size(), 0u);
}

TEST(ViewCullingFacingTriangles, APlaneThatFacesTheCameraKeepsItsTriangleWhateverItsNormals) {
  // A silhouette triangle of a coarse mesh: its plane faces the camera a little (cos 0.1),
  // while its smooth normals (averaged with the faces behind the silhouette, still on the
  // outward side of the plane) face away by more than the margin and slack (cos -0.45). The
  // final pass shows it by its plane, so its texels must be kept.
  const glm::vec3 camera(0, 0, 1e5f);
  const glm::vec3 away = glm::normalize(glm::vec3(1.0f, 0.0f, -0.5f));
  Mesh mesh = quad(glm::normalize(glm::vec3(1.0f, 0.0f, 0.1f)));
  mesh.normals.assign(4, away);
  FacingTriangleSelector selector;
  EXPECT_EQ(selector.select(mesh, {}, camera, 0.05f).size(), 6u);
  // The winding does not matter: the normals pick the side (reversed triangles, same result).
  Mesh reversed = mesh;
  reversed.indices = {0, 2, 1, 0, 3, 2};
  EXPECT_EQ(selector.select(reversed, {}, camera, 0.05f).size(), 6u);
  // Plane and normals both facing away: dropped.
  Mesh behind = quad(away);
  EXPECT_EQ(selector.select(behind, {}, camera, 0.05f).size(), 0u);
}

TEST(ViewCullingFacingTriangles, TrianglesIndexingPastTheMeshAreLeftOut) {
  Mesh mesh = quad({0, 0, 1});
  mesh.indices.insert(mesh.indices.end(), {0, 2, 4});
  FacingTriangleSelector selector;
  EXPECT_EQ(triangles(selector.select(mesh, {}, {0, 0, 10}, 0.05f)),
            (std::set<std::vector<std::uint32_t>>{{0, 1, 2}, {0, 2, 3}}));
}

// --- Texel fraction ---

TEST(ViewCullingTexelFraction, MeshFacingTheCameraKeepsEveryTexel) {
  TexelFractionEstimate estimate;
  estimate.addMesh(quad({0, 0, 1}), 0);
  EXPECT_DOUBLE_EQ(estimate.totalUvArea(), 1.0);
  EXPECT_DOUBLE_EQ(estimate.fraction({MeshPlacement{}}, {0, 0, 2}, 0.05f), 1.0);
  EXPECT_DOUBLE_EQ(estimate.fraction({MeshPlacement{}}, {0, 0, -2}, 0.05f), 0.0);
}

TEST(ViewCullingTexelFraction, MarginKeepsTrianglesFacingSlightlyAway) {
  // Normal at cos = -0.2 to the view; texels stay while dot(N, V) > -margin.
  TexelFractionEstimate estimate;
  estimate.addMesh(quad({std::sqrt(1.0f - 0.04f), 0.0f, -0.2f}), 0);
  EXPECT_DOUBLE_EQ(estimate.fraction({MeshPlacement{}}, {0, 0, 1e5f}, 0.25f), 1.0);
  EXPECT_DOUBLE_EQ(estimate.fraction({MeshPlacement{}}, {0, 0, 1e5f}, 0.15f), 0.0);
}

TEST(ViewCullingTexelFraction, ClosedSphereFromFarAwayKeepsHalf) {
  // Every band of the equirectangular unwrap holds 1/16 of the UV area. Seen from far along the
  // pole axis with no margin, a triangle is kept iff its normal has z > 0 (its dot with the view
  // is ~1e4 n_z - 0.1): exactly the 8 bands above the equator. From the other pole, the 8 below.
  const Mesh sphere = uvSphere(16, 32, 0.1f);
  TexelFractionEstimate estimate;
  estimate.addMesh(sphere, 0);
  EXPECT_NEAR(estimate.totalUvArea(), 1.0, 1e-6);
  EXPECT_NEAR(estimate.fraction({MeshPlacement{}}, {0, 0, 1e4f}, 0.0f), 0.5, 1e-9);
  EXPECT_NEAR(estimate.fraction({MeshPlacement{}}, {0, 0, -1e4f}, 0.0f), 0.5, 1e-9);
  // From inside the sphere nothing faces the camera.
  EXPECT_DOUBLE_EQ(estimate.fraction({MeshPlacement{}}, {0, 0, 0.01f}, 0.0f), 0.0);
}

TEST(ViewCullingTexelFraction, EachMeshUsesItsOwnPlacement) {
  // Two equal quads facing +z; the second is turned to face -z by its placement.
  TexelFractionEstimate estimate;
  estimate.addMesh(quad({0, 0, 1}), 0);
  estimate.addMesh(quad({0, 0, 1}), 1);
  MeshPlacement turned;
  const glm::mat4 rotation = glm::rotate(glm::mat4(1.0f), static_cast<float>(kPi), {0, 1, 0});
  turned.object_to_head = rotation;
  turned.normal_matrix = glm::mat3(rotation);
  EXPECT_NEAR(estimate.fraction({MeshPlacement{}, turned}, {0, 0, 2}, 0.05f), 0.5, 1e-12);
  EXPECT_NEAR(estimate.fraction({turned, turned}, {0, 0, 2}, 0.05f), 0.0, 1e-12);
}

// --- Dilation ring ---

std::vector<bool> rectangleChart(int size, int x0, int y0, int x1, int y1) {
  std::vector<bool> chart(static_cast<std::size_t>(size) * size, false);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) chart[static_cast<std::size_t>(y) * size + x] = true;
  }
  return chart;
}

// Brute force from the charts' side: every texel within `reach` (Chebyshev) of a chart texel,
// inside the texture, that is not chart itself.
std::set<std::pair<int, int>> ringByBruteForce(const std::vector<bool>& chart, int size,
                                               int reach) {
  std::set<std::pair<int, int>> ring;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      if (!chart[static_cast<std::size_t>(y) * size + x]) continue;
      for (int v = y - reach; v <= y + reach; ++v) {
        for (int u = x - reach; u <= x + reach; ++u) {
          if (u < 0 || v < 0 || u >= size || v >= size) continue;
          if (!chart[static_cast<std::size_t>(v) * size + u]) ring.insert({u, v});
        }
      }
    }
  }
  return ring;
}

// The spans' texels; fails the test when a span leaves the texture or two spans overlap.
std::set<std::pair<int, int>> spanTexels(const std::vector<DilationRingSpan>& spans, int size) {
  std::set<std::pair<int, int>> texels;
  for (const DilationRingSpan& s : spans) {
    EXPECT_GE(s.y, 0);
    EXPECT_LT(s.y, size);
    EXPECT_GE(s.x0, 0);
    EXPECT_LE(s.x0, s.x1);
    EXPECT_LT(s.x1, size);
    for (int x = s.x0; x <= s.x1; ++x) {
      EXPECT_TRUE(texels.insert({x, s.y}).second) << "texel " << x << "," << s.y << " twice";
    }
  }
  return texels;
}

TEST(ViewCullingDilationRing, CoversExactlyTheGutterWithinReachOfARectangle) {
  // An 8 x 4 chart at (10..17, 12..15), reach 3: the 14 x 10 rectangle around it less the chart.
  const int size = 32, reach = 3;
  const std::vector<bool> chart = rectangleChart(size, 10, 12, 17, 15);
  const auto texels = spanTexels(dilationRingSpans(chart, size, reach), size);
  EXPECT_EQ(texels.size(), static_cast<std::size_t>(14 * 10 - 8 * 4));
  EXPECT_EQ(texels, ringByBruteForce(chart, size, reach));
  // One run per row beside the chart (left and right), one per row above and below.
  EXPECT_EQ(dilationRingSpans(chart, size, reach).size(), static_cast<std::size_t>(4 * 2 + 6));
}

TEST(ViewCullingDilationRing, StaysInsideTheTextureAtItsCorner) {
  // A 4 x 4 chart in the corner (0..3, 28..31), reach 4: the ring is clipped to (0..7, 24..31)
  // less the chart.
  const int size = 32, reach = 4;
  const std::vector<bool> chart = rectangleChart(size, 0, 28, 3, 31);
  const auto texels = spanTexels(dilationRingSpans(chart, size, reach), size);
  EXPECT_EQ(texels.size(), static_cast<std::size_t>(8 * 8 - 4 * 4));
  EXPECT_EQ(texels, ringByBruteForce(chart, size, reach));
}

TEST(ViewCullingDilationRing, GutterBetweenTwoChartsIsCoveredOnce) {
  const int size = 24, reach = 2;
  std::vector<bool> chart = rectangleChart(size, 2, 2, 8, 20);
  const std::vector<bool> second = rectangleChart(size, 12, 5, 20, 9);
  for (std::size_t i = 0; i < chart.size(); ++i) chart[i] = chart[i] || second[i];
  EXPECT_EQ(spanTexels(dilationRingSpans(chart, size, reach), size),
            ringByBruteForce(chart, size, reach));
}

TEST(ViewCullingDilationRing, NoReachNoRing) {
  const std::vector<bool> chart = rectangleChart(16, 4, 4, 8, 8);
  EXPECT_TRUE(dilationRingSpans(chart, 16, 0).empty());
}

TEST(ViewCullingDilationRing, ChartTexelsAreThoseAtLeastHalfCovered) {
  // Alpha 127, 128, 0, 255 in a 2 x 2 map.
  const std::vector<std::uint8_t> rgba8 = {9, 9, 9, 127, 9, 9, 9, 128, 9, 9, 9, 0, 0, 0, 0, 255};
  EXPECT_EQ(chartTexelsFromAlpha(rgba8, 2), (std::vector<bool>{false, true, false, true}));
}

// --- Head sphere ---

TEST(ViewCullingHeadSphere, SkinAloneBoundsTheHead) {
  Scene scene;
  SceneObject skin;
  skin.mesh = cube();  // -0.5..0.5 on each axis
  skin.model = glm::translate(glm::mat4(1.0f), {0.0f, 1.0f, 0.0f});
  SceneObject hair = skin;
  hair.role = MeshRole::kHair;
  hair.model = glm::translate(glm::mat4(1.0f), {5.0f, 0.0f, 0.0f});
  scene.objects = {hair, skin};
  const BoundingSphere head = headBoundingSphere(scene);
  EXPECT_NEAR(glm::distance(head.center, glm::dvec3(0.0, 1.0, 0.0)), 0.0, 1e-6);
  EXPECT_NEAR(head.radius_m, std::sqrt(3.0) / 2.0, 1e-6);
  // Without skin, everything counts: -0.5..5.5 in x.
  scene.objects = {hair, hair};
  scene.objects[1].model = glm::mat4(1.0f);
  EXPECT_NEAR(headBoundingSphere(scene).center.x, 2.5, 1e-6);
}

}  // namespace
}  // namespace skin
