// Surface diffusion with the six-Gaussian skin profile: the profile conserves energy, a
// constant irradiance stays constant, and a step edge blurs into the profile's sum of erfs.
#include <gtest/gtest.h>

#include <cmath>

#include "reference/surface_diffusion.hpp"
#include "reference_test_scenes.hpp"
#include "scene/skin_profile.hpp"

namespace skin {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<DiffusionSample> sampleMesh(const Mesh& mesh, double scale_to_mm, double spacing_mm) {
  std::vector<DiffusionSample> samples;
  std::vector<TrianglePoint> points;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const glm::dvec3 a = glm::dvec3(mesh.positions[mesh.indices[3 * t]]) * scale_to_mm;
    const glm::dvec3 b = glm::dvec3(mesh.positions[mesh.indices[3 * t + 1]]) * scale_to_mm;
    const glm::dvec3 c = glm::dvec3(mesh.positions[mesh.indices[3 * t + 2]]) * scale_to_mm;
    points.clear();
    placeTriangleSamples(a, b, c, spacing_mm, points);
    for (const TrianglePoint& p : points) {
      samples.push_back({a * (1 - p.u - p.v) + b * p.u + c * p.v, p.area, glm::dvec3(0.0)});
    }
  }
  return samples;
}

TEST(SkinProfile, WeightsOfEachChannelSumToOne) {
  glm::dvec3 sum(0.0);
  for (const SkinProfileGaussian& g : skinProfileGaussians()) sum += g.weight;
  EXPECT_NEAR(sum.r, 1.0, 1e-12);
  EXPECT_NEAR(sum.g, 1.0, 1e-12);
  EXPECT_NEAR(sum.b, 1.0, 1e-12);
}

TEST(SkinProfile, ProfileIntegratesToOneOverThePlane) {
  // ∫ R(r) 2πr dr by the midpoint rule out to 30 mm (13σ of the widest Gaussian).
  glm::dvec3 total(0.0);
  const double dr = 1e-4;
  for (double r = dr / 2; r < 30.0; r += dr) total += skinProfile(r) * (2 * kPi * r * dr);
  EXPECT_NEAR(total.r, 1.0, 1e-6);
  EXPECT_NEAR(total.g, 1.0, 1e-6);
  EXPECT_NEAR(total.b, 1.0, 1e-6);
}

TEST(TriangleSamples, ShareTheAreaEquallyAndLieInside) {
  const glm::dvec3 a(0, 0, 0), b(3, 0, 0), c(0, 2, 0);  // area 3 mm²
  std::vector<TrianglePoint> points;
  placeTriangleSamples(a, b, c, 0.5, points);
  const int k = static_cast<int>(std::ceil(std::sqrt(3.0) / 0.5));
  ASSERT_EQ(points.size(), static_cast<std::size_t>(k * k));
  double area = 0.0;
  glm::dvec2 mean(0.0);
  for (const TrianglePoint& p : points) {
    EXPECT_GT(p.u, 0.0);
    EXPECT_GT(p.v, 0.0);
    EXPECT_LT(p.u + p.v, 1.0);
    EXPECT_DOUBLE_EQ(p.area, 3.0 / (k * k));
    area += p.area;
    mean += glm::dvec2(p.u, p.v);
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
  // Equal-area sub-triangles: the samples' mean is the centroid.
  mean /= static_cast<double>(points.size());
  EXPECT_NEAR(mean.x, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(mean.y, 1.0 / 3.0, 1e-12);
}

TEST(SurfaceDiffusion, ConstantIrradianceOnAClosedSphereStaysConstant) {
  // A 12 mm sphere: strongly curved at the profile's scale, so the kernel sums found differ
  // from 1; normalising by them keeps a constant constant.
  const Mesh sphere = test::makeSphereMesh(12.0f, 48, 96);
  std::vector<DiffusionSample> samples = sampleMesh(sphere, 1.0, 0.4);
  for (DiffusionSample& s : samples) s.irradiance = glm::dvec3(0.7, 0.5, 0.3);
  const SurfaceDiffusion diffusion(samples);
  for (std::size_t i = 0; i < samples.size(); i += 97) {
    const glm::dvec3 m =
        diffusion.diffusedIrradiance(samples[i].position_mm, glm::dvec3(0.7, 0.5, 0.3));
    EXPECT_NEAR(m.r, 0.7, 0.007);
    EXPECT_NEAR(m.g, 0.5, 0.005);
    EXPECT_NEAR(m.b, 0.3, 0.003);
  }
}

TEST(SurfaceDiffusion, DirectionalLightOnASphereKeepsItsTotalEnergy) {
  // E = max(N·L, 0) on a 12 mm sphere: diffusion moves light across the terminator but the
  // area-weighted total must stay what came in.
  const Mesh sphere = test::makeSphereMesh(12.0f, 48, 96);
  std::vector<DiffusionSample> samples = sampleMesh(sphere, 1.0, 0.4);
  const glm::dvec3 light = glm::normalize(glm::dvec3(0.3, 0.8, 0.5));
  for (DiffusionSample& s : samples) {
    s.irradiance = glm::dvec3(std::max(glm::dot(glm::normalize(s.position_mm), light), 0.0));
  }
  const SurfaceDiffusion diffusion(samples);
  glm::dvec3 in(0.0), out(0.0);
  double moved = 0.0;
  for (const DiffusionSample& s : samples) {
    const glm::dvec3 m = diffusion.diffusedIrradiance(s.position_mm, s.irradiance);
    in += s.irradiance * s.area_mm2;
    out += m * s.area_mm2;
    moved += std::abs(m.r - s.irradiance.r) * s.area_mm2;
  }
  EXPECT_NEAR(out.r / in.r, 1.0, 0.01);
  EXPECT_NEAR(out.g / in.g, 1.0, 0.01);
  EXPECT_NEAR(out.b / in.b, 1.0, 0.01);
  EXPECT_GT(moved / in.r, 0.01);  // and the red channel did diffuse
}

TEST(SurfaceDiffusion, StepEdgeOnAPlaneBlursIntoTheSumOfErfs) {
  // 60 mm plane, lit for x < 0: far from the borders the result is Σ w_i Φ(-x/σ_i).
  const Mesh plane = test::makePlaneMesh(60.0f, 60);
  std::vector<DiffusionSample> samples = sampleMesh(plane, 1.0, 0.25);
  for (DiffusionSample& s : samples) s.irradiance = glm::dvec3(s.position_mm.x < 0.0 ? 1.0 : 0.0);
  const SurfaceDiffusion diffusion(samples);
  for (double x = -8.0; x <= 8.0; x += 0.25) {
    if (std::abs(x) < 0.3) continue;  // within 3.75σ of the delta-treated narrowest Gaussian
    const glm::dvec3 m =
        diffusion.diffusedIrradiance(glm::dvec3(x, 0.3, 0.0), glm::dvec3(x < 0.0 ? 1.0 : 0.0));
    const glm::dvec3 expected = skinProfileStepResponse(x);
    EXPECT_NEAR(m.r, expected.r, 0.005) << "x = " << x << " mm";
    EXPECT_NEAR(m.g, expected.g, 0.005) << "x = " << x << " mm";
    EXPECT_NEAR(m.b, expected.b, 0.005) << "x = " << x << " mm";
  }
  // Red spreads furthest: at 2 mm into the shadow it keeps visibly more light than blue.
  const glm::dvec3 m = diffusion.diffusedIrradiance({2.0, 0.3, 0.0}, glm::dvec3(0.0));
  EXPECT_GT(m.r, 0.04);
  EXPECT_LT(m.b, 0.001);
}

TEST(SurfaceDiffusion, NarrowGaussiansActAsADelta) {
  // By default only the narrowest (v = 0.0064 mm²); with a threshold of 0.05 mm² the two.
  EXPECT_NEAR(SurfaceDiffusion({}).deltaWeight().r, 0.233, 1e-12);
  DiffusionOptions options;
  options.delta_variance_mm2 = 0.05;
  const SurfaceDiffusion diffusion({}, options);
  EXPECT_NEAR(diffusion.deltaWeight().r, 0.333, 1e-12);
  EXPECT_NEAR(diffusion.deltaWeight().g, 0.791, 1e-12);
  EXPECT_NEAR(diffusion.deltaWeight().b, 0.993, 1e-12);
  // With no samples at all, every Gaussian falls back to the point's own irradiance.
  const glm::dvec3 m = diffusion.diffusedIrradiance({0, 0, 0}, glm::dvec3(2.0));
  EXPECT_NEAR(m.r, 2.0, 1e-12);
  EXPECT_NEAR(diffusion.cellSizeMm(), 3.0 * std::sqrt(7.41), 1e-12);
}

}  // namespace
}  // namespace skin
