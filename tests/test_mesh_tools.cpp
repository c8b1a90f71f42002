// Computed normals and tangents checked against the analytic ones of a sphere, and the
// validation helpers the loader relies on.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/mesh_tools.hpp"

namespace skin {
namespace {

constexpr float kPi = 3.14159265358979f;

// UV sphere, u = φ/2π around +Y, v = θ/π from the north pole; the u = 0/1 seam and the
// pole rings are duplicated vertices, as exporters write them.
Mesh uvSphere(int rings, int segments, float radius) {
  Mesh m;
  for (int r = 0; r <= rings; ++r) {
    const float theta = kPi * static_cast<float>(r) / rings;
    const float sin_theta = r == 0 || r == rings ? 0.0f : std::sin(theta);  // exact poles
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * kPi * static_cast<float>(s % segments) / segments;
      m.positions.push_back(radius * glm::vec3(sin_theta * std::cos(phi), std::cos(theta),
                                               -sin_theta * std::sin(phi)));
      m.uv0.push_back({static_cast<float>(s) / segments, static_cast<float>(r) / rings});
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
  removeDegenerateTriangles(m);  // the pole rows hold zero-area triangles
  return m;
}

float angleDeg(glm::vec3 a, glm::vec3 b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f)) *
         180.0f / kPi;
}

TEST(SmoothNormals, MatchTheSphereNormalsWithinOneDegree) {
  Mesh m = uvSphere(32, 64, 0.1f);
  computeSmoothNormals(m);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  float worst = 0.0f;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    worst = std::max(worst, angleDeg(m.normals[i], m.positions[i]));
    EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-5f);
  }
  EXPECT_LT(worst, 1.0f);
}

TEST(SmoothNormals, SeamDuplicatesGetTheSameNormal) {
  Mesh m = uvSphere(16, 32, 1.0f);
  computeSmoothNormals(m);
  for (int r = 1; r < 16; ++r) {  // u = 0 and u = 1 columns share positions
    const std::size_t a = r * 33, b = a + 32;
    EXPECT_LT(angleDeg(m.normals[a], m.normals[b]), 1e-3f) << "ring " << r;
  }
}

TEST(SmoothNormals, AngleWeightingIgnoresHowAFaceIsSplit) {
  // A cube corner at the origin: the x = 0 face is split into two triangles at the corner,
  // the others are one triangle each. Angle weighting still gives the diagonal.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 1}};
  m.indices = {0, 2, 1,  // z = 0 face, normal -z
               0, 1, 3,  // y = 0 face, normal -y
               0, 3, 4,  // x = 0 face, two halves, normal -x
               0, 4, 2};
  computeSmoothNormals(m);
  EXPECT_LT(angleDeg(m.normals[0], glm::vec3(-1, -1, -1)), 1e-3f);
}

TEST(Tangents, FollowDpDuOnTheSphereAndCarryHandedness) {
  Mesh m = uvSphere(32, 64, 0.1f);
  computeSmoothNormals(m);
  computeTangents(m, m.uv0);
  ASSERT_EQ(m.tangents.size(), m.positions.size());
  float worst = 0.0f;
  for (int r = 2; r <= 30; ++r) {  // away from the poles, where dP/du vanishes
    for (int s = 0; s <= 64; ++s) {
      const std::size_t i = r * 65 + s;
      const float phi = 2.0f * kPi * s / 64;
      const glm::vec3 dpdu(-std::sin(phi), 0.0f, -std::cos(phi));  // d/dφ of the position
      const glm::vec3 t(m.tangents[i]);
      worst = std::max(worst, angleDeg(t, dpdu));
      EXPECT_NEAR(glm::dot(t, m.normals[i]), 0.0f, 1e-4f);
      // v grows from the north pole down: dP/dv points to -Y on the sphere's front.
      const glm::vec3 bitangent = glm::cross(m.normals[i], t) * m.tangents[i].w;
      const float theta = kPi * r / 32;
      const glm::vec3 dpdv(std::cos(theta) * std::cos(phi), -std::sin(theta),
                           -std::cos(theta) * std::sin(phi));
      EXPECT_GT(glm::dot(bitangent, dpdv), 0.9f) << "vertex " << i;
    }
  }
  // Interior vertices average the chords on both sides and land on dP/du; seam vertices see
  // one side only, so they lag by up to half a segment (180°/64 = 2.8°).
  EXPECT_LT(worst, 180.0f / 64.0f + 0.05f);
}

TEST(Tangents, MirroredUvsFlipTheHandedness) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.indices = {0, 1, 2};
  computeTangents(m, {{0, 0}, {1, 0}, {0, 1}});
  EXPECT_EQ(m.tangents[0].w, 1.0f);
  computeTangents(m, {{1, 0}, {0, 0}, {1, 1}});  // u mirrored
  EXPECT_EQ(m.tangents[0].w, -1.0f);
  EXPECT_LT(angleDeg(glm::vec3(m.tangents[0]), glm::vec3(-1, 0, 0)), 1e-3f);
}

TEST(Degenerate, DropsRepeatedIndicesAndZeroAreaTriangles) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  m.indices = {0, 1, 2,   // fine
               0, 0, 1,   // repeated index
               0, 1, 3};  // collinear
  EXPECT_EQ(removeDegenerateTriangles(m), 2u);
  EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(Degenerate, TheThresholdDoesNotDependOnUnits) {
  for (float scale : {1e-3f, 1.0f, 1e3f}) {
    Mesh m;
    m.positions = {{0, 0, 0}, {scale, 0, 0}, {0, scale, 0}};
    m.indices = {0, 1, 2};
    EXPECT_EQ(removeDegenerateTriangles(m), 0u) << scale;
  }
}

TEST(Validation, FindsTheFirstBadElement) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2, 0, 3, 1};
  EXPECT_EQ(firstIndexOutOfRange(m), std::optional<std::size_t>(4));
  EXPECT_EQ(firstUvOutsideUnitSquare({{0, 0}, {1, 1}, {0.5f, 1.01f}}),
            std::optional<std::size_t>(2));
  EXPECT_FALSE(firstUvOutsideUnitSquare({{0, 0}, {1, 1}}));
  EXPECT_EQ(firstNonFinite(std::vector<glm::vec3>{{0, 0, 0}, {NAN, 0, 0}}),
            std::optional<std::size_t>(1));
  std::vector<glm::vec3> normals = {{0, 0, 2}, {0, 0, 0}};
  EXPECT_FALSE(normalizeNormals(normals));
  EXPECT_EQ(normals[0], glm::vec3(0, 0, 1));
}

TEST(Bounds, WorldBoundsApplyTheModelMatrix) {
  Scene scene;
  SceneObject obj;
  obj.mesh.edit().positions = {{-1, -1, -1}, {1, 1, 1}};
  obj.model = glm::translate(glm::mat4(1.0f), glm::vec3(10, 0, 0)) *
              glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
  scene.objects.push_back(obj);
  const Bounds b = worldBounds(scene);
  EXPECT_EQ(b.min, glm::vec3(9.5f, -0.5f, -0.5f));
  EXPECT_EQ(b.max, glm::vec3(10.5f, 0.5f, 0.5f));
  EXPECT_EQ(worldBounds(Scene{}).radius(), 0.0f);
}

TEST(UvRemap, FitsTheBoundsIntoTheUnitSquareKeepingTheAspect) {
  std::vector<glm::vec2> uv = {{-1, 0}, {5, 1}, {2, 3}};
  const UvRange was = remapUvsIntoUnitSquare(uv);
  EXPECT_EQ(was.min, glm::vec2(-1, 0));
  EXPECT_EQ(was.max, glm::vec2(5, 3));
  // The longer side (6 in u) becomes 1; v keeps its proportion, 3/6.
  EXPECT_EQ(uv[0], glm::vec2(0, 0));
  EXPECT_EQ(uv[1], glm::vec2(1, 1.0f / 6));
  EXPECT_EQ(uv[2], glm::vec2(0.5f, 0.5f));
  std::vector<glm::vec2> point = {{3, 3}, {3, 3}};
  remapUvsIntoUnitSquare(point);  // nothing to fit
  EXPECT_EQ(point[1], glm::vec2(3, 3));
}

// A square of side 0.5 at a 256² raster holds exactly 128² texel centres.
TEST(UvOverlapCheck, TwoTrianglesSharingAnEdgeCoverTheSquareOnce) {
  const std::vector<glm::vec2> uv = {{0, 0}, {0.5f, 0}, {0.5f, 0.5f}, {0, 0.5f}};
  const auto o = measureUvOverlap(uv, {0, 1, 2, 0, 2, 3});
  ASSERT_TRUE(o);
  EXPECT_EQ(o->covered_texels, 128u * 128u - 128u);  // the diagonal's centres lie on the edge
  EXPECT_EQ(o->overlapping_texels, 0u);
}

TEST(UvOverlapCheck, AMirroredCopyOnTopOverlapsEverywhere) {
  const std::vector<glm::vec2> uv = {{0, 0}, {0.5f, 0}, {0.5f, 0.5f}, {0, 0.5f}};
  // Second quad: the same UVs wound the other way, as a mirrored half of a face is.
  const auto o = measureUvOverlap(uv, {0, 1, 2, 0, 2, 3, 2, 1, 0, 3, 2, 0});
  ASSERT_TRUE(o);
  EXPECT_EQ(o->overlapping_texels, o->covered_texels);
  EXPECT_GT(o->covered_texels, 0u);
  // Half the square each: no overlap.
  const auto half = measureUvOverlap(uv, {0, 1, 2, 2, 3, 0});
  EXPECT_EQ(half->overlapping_texels, 0u);
}

TEST(UvOverlapCheck, GivesUpPastItsBudget) {
  const std::vector<glm::vec2> uv = {{0, 0}, {1, 0}, {1, 1}};
  EXPECT_FALSE(measureUvOverlap(uv, {0, 1, 2}, 256, 1000));
  EXPECT_TRUE(measureUvOverlap(uv, {0, 1, 2}, 256, 256 * 256));
}

// The bounding sphere touches the view cone: the angle between the view axis and the line
// to the sphere's edge is half the field of view.
TEST(Framing, TheBoundingSphereJustFitsTheNarrowerFieldOfView) {
  const Bounds b{{-0.1f, -0.2f, 0.0f}, {0.1f, 0.2f, 0.2f}};
  for (float aspect : {1.0f, 1.6f, 0.5f}) {
    const Camera c = frameBounds(b, 30.0f, aspect);
    EXPECT_EQ(c.target, b.center());
    EXPECT_FLOAT_EQ(c.position.x, b.center().x);
    EXPECT_FLOAT_EQ(c.position.y, b.center().y);
    const float d = c.position.z - b.center().z;
    const float hfov = 2.0f * std::atan(std::tan(glm::radians(15.0f)) * aspect);
    const float half = 0.5f * std::min(glm::radians(30.0f), hfov);
    EXPECT_NEAR(std::asin(b.radius() / d), half, 1e-5f) << aspect;
    EXPECT_GT(c.near_m, 0.0f);
    EXPECT_LT(c.near_m, d - b.radius());
    EXPECT_GT(c.far_m, d + b.radius());
    EXPECT_FLOAT_EQ(c.vertical_fov_deg, 30.0f);
  }
}

}  // namespace
}  // namespace skin
