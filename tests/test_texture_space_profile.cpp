// The skin profile applied on the CPU in texture space: light is neither gained nor lost, a
// straight step becomes the profile's closed-form edge response, the kernel-size multiplier
// scales distance, and texels off the charts take no part.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reference/texture_space_profile.hpp"
#include "scene/skin_profile.hpp"

namespace skin {
namespace {

// A size² map, every texel on a chart with the given scale, E = 0 everywhere.
struct Map {
  LightMapTexels light;
  std::vector<float> mm_per_texel_uv;
  std::vector<float> stretch_coverage;
  std::vector<float> multiplier;

  Map(int size, float su_mm, float sv_mm) {
    const std::size_t n = static_cast<std::size_t>(size) * size;
    light.size = size;
    light.rgb.assign(3 * n, 0.f);
    light.coverage.assign(n, 1.f);
    stretch_coverage.assign(n, 1.f);
    mm_per_texel_uv.resize(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      mm_per_texel_uv[2 * i] = su_mm;
      mm_per_texel_uv[2 * i + 1] = sv_mm;
    }
  }
  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * light.size + x; }
  void set(int x, int y, float r, float g, float b) {
    light.rgb[3 * at(x, y)] = r;
    light.rgb[3 * at(x, y) + 1] = g;
    light.rgb[3 * at(x, y) + 2] = b;
  }
  std::vector<float> blurred() const {
    return applySkinProfileInTextureSpace(light, mm_per_texel_uv, stretch_coverage, multiplier);
  }
};

// Charts of any shape and scale, a varying multiplier: a constant light map comes back
// unchanged (each Gaussian is normalised over the chart texels it reaches), and the gutters'
// values (here 7, far from the charts' 0.5) neither leak in nor change.
TEST(TextureSpaceProfile, AConstantLightMapStaysConstant) {
  const int size = 96;
  Map map(size, 0.3f, 0.3f);
  map.multiplier.resize(static_cast<std::size_t>(size) * size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::size_t i = map.at(x, y);
      map.mm_per_texel_uv[2 * i] = 0.15f + 0.004f * x;
      map.mm_per_texel_uv[2 * i + 1] = 0.4f - 0.002f * y;
      map.multiplier[i] = 1.0f + static_cast<float>(x + y) / (2 * size);
      const bool disc = std::hypot(x - 40.0, y - 50.0) < 30.0;
      const bool band = y >= 85 && y < 92;
      if (disc || band) {
        map.set(x, y, 0.5f, 0.25f, 0.125f);
      } else {
        map.set(x, y, 7.f, 7.f, 7.f);
        // Off the charts by either coverage.
        (x % 2 ? map.light.coverage : map.stretch_coverage)[i] = x % 3 ? 0.f : 0.49f;
      }
    }
  }
  const std::vector<std::uint8_t> chart = chartTexels(map.light, map.stretch_coverage);
  const std::vector<float> out = map.blurred();
  int charted = 0;
  for (std::size_t i = 0; i < chart.size(); ++i) {
    if (chart[i]) {
      ++charted;
      EXPECT_NEAR(out[3 * i], 0.5f, 1e-6) << i;
      EXPECT_NEAR(out[3 * i + 1], 0.25f, 1e-6) << i;
      EXPECT_NEAR(out[3 * i + 2], 0.125f, 1e-6) << i;
    } else {
      EXPECT_EQ(out[3 * i], 7.f) << i;
    }
  }
  EXPECT_GT(charted, 2000);
}

// One texel row as a 1-D problem: with 40 mm per texel along v no Gaussian (3σ·m ≤ 16.4 mm)
// reaches the next row, so each is a 1-D Gaussian along u, whose step response equals the 2-D
// profile's across a straight edge, Φ(−x/σ). E = 1 left of the map's middle texel edge, 0 right
// of it, at `su` mm per texel; texels within the widest window's reach of the border are left
// out. Two things separate the sum from Φ, and the tolerance per channel is their bound: the
// cut at 3σ, at most Φ(−3) = 0.00135 of a Gaussian's weight, and the point sampling of a
// Gaussian σ/h texels wide, a midpoint rule whose error is at most h²/24 · max|G'| =
// h²/24 · e^(−1/2) / (σ²√(2π)) of its weight (the first Euler–Maclaurin term; ×1.25 for the
// rest). At 0.05 mm the narrowest Gaussian (σ 0.08 mm) spans 1.6 texels: blue's bound is 0.0048.
void expectStepResponse(float multiplier, float su_mm, int size) {
  Map map(size, su_mm, 40.f);
  const int rows = 4;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      if (y >= rows) map.light.coverage[map.at(x, y)] = 0.f;
      if (x < size / 2) map.set(x, y, 1.f, 1.f, 1.f);
    }
  }
  if (multiplier != 1.f) map.multiplier.assign(static_cast<std::size_t>(size) * size, multiplier);
  const std::vector<float> out = map.blurred();
  glm::dvec3 tolerance(0.0);
  for (const SkinProfileGaussian& g : skinProfileGaussians()) {
    const double variance = g.variance_mm2 * multiplier * multiplier;
    const double sampling =
        su_mm * su_mm / 24.0 * std::exp(-0.5) / (variance * std::sqrt(2.0 * 3.14159265358979));
    tolerance += g.weight * (0.00135 + 1.25 * sampling);
  }
  const double reach_mm = 3.0 * std::sqrt(skinProfileGaussians().back().variance_mm2) * multiplier;
  const int margin = static_cast<int>(std::ceil(reach_mm / su_mm)) + 1;
  ASSERT_LT(margin, size / 2);
  double worst[3] = {0, 0, 0};
  for (int y = 0; y < rows; ++y) {
    for (int x = margin; x < size - margin; ++x) {
      const double x_mm = (x + 0.5 - size / 2) * su_mm;
      const glm::dvec3 expected = skinProfileStepResponse(x_mm / multiplier);
      for (int c = 0; c < 3; ++c) {
        worst[c] = std::max(worst[c], std::abs(out[3 * map.at(x, y) + c] - expected[c]));
      }
    }
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(worst[c], tolerance[c]) << "channel " << c << " multiplier " << multiplier;
  }
}

TEST(TextureSpaceProfile, AStraightStepGivesTheProfilesEdgeResponse) {
  expectStepResponse(1.f, 0.05f, 512);
}

TEST(TextureSpaceProfile, MultiplierTwoGivesTheResponseAtHalfTheDistance) {
  expectStepResponse(2.f, 0.05f, 1024);
}

// The same step along v on an isotropic 0.2 mm map, in 2-D: every Gaussian is now a disc cut
// at 3σ (1.1% of a 2-D Gaussian's mass lies outside), and the narrow Gaussians are sampled
// coarsely (σ 0.08 mm is 0.4 texel): next to the edge the texel can only say "lit" or "dark".
// Away from it (≥ 1.5 texels) both effects stay within the stated bound.
TEST(TextureSpaceProfile, AStepAlongVInTwoDimensionsAtTexelResolution) {
  const int size = 160;
  const float s_mm = 0.2f;
  Map map(size, s_mm, s_mm);
  for (int y = 0; y < size / 2; ++y) {
    for (int x = 0; x < size; ++x) map.set(x, y, 1.f, 1.f, 1.f);
  }
  const std::vector<float> out = map.blurred();
  const int margin = static_cast<int>(std::ceil(3.0 * std::sqrt(7.41) / s_mm)) + 1;
  double worst_near[3] = {0, 0, 0}, worst_far[3] = {0, 0, 0};
  for (int y = margin; y < size - margin; ++y) {
    const double v_mm = (y + 0.5 - size / 2) * s_mm;
    const glm::dvec3 expected = skinProfileStepResponse(v_mm);
    const bool near_edge = std::abs(v_mm) < 1.5 * s_mm;
    for (int x = margin; x < size - margin; x += 7) {
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(out[3 * map.at(x, y) + c] - expected[c]);
        double& worst = near_edge ? worst_near[c] : worst_far[c];
        worst = std::max(worst, d);
      }
    }
  }
  for (int c = 0; c < 3; ++c) {
    // Measured 0.0020 / 0.0042 / 0.0036 (r, g, b) away from the edge and 0.017 / 0.034 / 0.047
    // next to it, where the sub-texel Gaussians (weights 0.233 / 0.455 / 0.649) see one texel.
    EXPECT_LT(worst_far[c], 5e-3) << "channel " << c;
    EXPECT_LT(worst_near[c], 0.06) << "channel " << c;
  }
}

TEST(TextureSpaceProfile, RejectsMismatchedSizesAndBadScales) {
  Map map(8, 0.3f, 0.3f);
  std::vector<float> short_stretch(10, 0.3f);
  EXPECT_THROW(applySkinProfileInTextureSpace(map.light, short_stretch, map.stretch_coverage, {}),
               std::invalid_argument);
  EXPECT_THROW(applySkinProfileInTextureSpace(map.light, map.mm_per_texel_uv, map.stretch_coverage,
                                              std::vector<float>(3, 1.f)),
               std::invalid_argument);
  map.mm_per_texel_uv[6] = 0.f;
  EXPECT_THROW(map.blurred(), std::invalid_argument);
}

TEST(BlurError, IdenticalImagesGiveZeroAndAScaleGivesItsFactor) {
  const std::vector<std::uint8_t> chart = {1, 1, 0, 1};
  const std::vector<float> cpu = {1, 2, 3, 4, 5, 6, 7, 8, 9, 1, 1, 1};
  BlurErrors e = blurError(cpu, cpu, chart);
  EXPECT_EQ(e.texels, 3u);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(e.relative_l2[c], 0.0);

  std::vector<float> gpu = cpu;
  for (float& v : gpu) v *= 1.1f;
  gpu[6] = 1000.f;  // off the charts
  e = blurError(cpu, gpu, chart);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.relative_l2[c], 0.1, 1e-6) << c;

  gpu[9] = std::numeric_limits<float>::quiet_NaN();  // a chart texel read back as NaN
  e = blurError(cpu, gpu, chart);
  EXPECT_EQ(e.texels, 2u);
  EXPECT_EQ(e.non_finite_texels, 1u);
  EXPECT_NEAR(e.relative_l2[0], 0.1, 1e-6);
  EXPECT_THROW(blurError(cpu, gpu, {1, 1}), std::invalid_argument);
}

TEST(BlurError, AChannelWithNoLightIsNaN) {
  const std::vector<float> cpu = {1, 0, 2, 3, 0, 4};
  const BlurErrors e = blurError(cpu, cpu, {1, 1});
  EXPECT_EQ(e.relative_l2[0], 0.0);
  EXPECT_TRUE(std::isnan(e.relative_l2[1]));
}

}  // namespace
}  // namespace skin
