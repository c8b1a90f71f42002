// The numbers behind the Poisson-disc blur: profile, taps, and the fit of passes to profile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "passes/blur_kernel.hpp"

namespace skin {
namespace {

TEST(SkinProfile, EachChannelsWeightsSumToOne) {
  glm::dvec3 sum(0.0);
  for (const auto& g : skinProfileGaussians()) sum += g.weight;
  EXPECT_NEAR(sum.r, 1.0, 1e-9);
  EXPECT_NEAR(sum.g, 1.0, 1e-9);
  EXPECT_NEAR(sum.b, 1.0, 1e-9);
}

TEST(SkinProfile, RedScattersFarthest) {
  const glm::dvec3 v = skinProfileVariance();
  EXPECT_GT(v.r, v.g);
  EXPECT_GT(v.g, v.b);
  // By hand: red = 0.233*0.0064 + 0.1*0.0484 + 0.118*0.187 + 0.113*0.567 + 0.358*1.99 +
  // 0.078*7.41 = 1.3829 mm^2.
  EXPECT_NEAR(v.r, 1.38286, 1e-4);
}

TEST(PoissonDisc, CentreFirstAllInsideUnitDiscFarthestOnRim) {
  const auto taps = poissonDiscTaps(12, 7);
  ASSERT_EQ(taps.size(), 13u);
  EXPECT_EQ(taps[0], glm::vec2(0.0f));
  float farthest = 0.0f;
  for (const auto& t : taps) {
    EXPECT_LE(glm::length(t), 1.0f + 1e-6f);
    farthest = std::max(farthest, glm::length(t));
  }
  EXPECT_NEAR(farthest, 1.0f, 1e-6f);
}

TEST(PoissonDisc, DeterministicAndWellSpread) {
  const auto a = poissonDiscTaps(16, 42);
  const auto b = poissonDiscTaps(16, 42);
  EXPECT_EQ(a, b);
  // Poisson-disc property: no two taps closer than a fraction of the mean spacing.
  float nearest = 10.0f;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = i + 1; j < a.size(); ++j)
      nearest = std::min(nearest, glm::distance(a[i], a[j]));
  }
  EXPECT_GT(nearest, 0.25f);
}

TEST(BlurFit, StageWeightsConserveEnergyAndMatchTheProfilesVariance) {
  const glm::dvec3 profile = skinProfileVariance();
  for (int passes : {1, 2, 3, 4, 5, 8, 64}) {
    const auto kernels = fitBlurKernels(passes, 12);
    ASSERT_EQ(kernels.size(), static_cast<std::size_t>(passes));
    // Stage 0 (the unblurred input) plus every pass's stage: each channel's weights sum to 1.
    glm::dvec3 total(kernels.front().source_weight);
    glm::dvec3 cumulative(0.0), mean_variance(0.0);
    for (const auto& k : kernels) {
      for (int c = 0; c < 3; ++c) EXPECT_GE(k.stage_weight[c], 0.0f) << passes;
      total += glm::dvec3(k.stage_weight);
      cumulative += k.variance_mm2;
      mean_variance += glm::dvec3(k.stage_weight) * cumulative;
    }
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(total[c], 1.0, 1e-6) << passes;
      // The light travels as far on average as in skin: within 1% from two passes on (one
      // pass has one free variance for three channels).
      EXPECT_NEAR(mean_variance[c], profile[c], (passes == 1 ? 0.06 : 0.01) * profile[c])
          << passes << " passes, channel " << c;
    }
  }
}

TEST(BlurFit, EveryPassIsGreyOnADiscOfTwoAndAHalfSigma) {
  // The colour of the scattering lives in the stage weights; each pass's filter is the same
  // for all channels, with exactly the variance the fit asks of it.
  for (int passes : {1, 3, 8}) {
    for (const auto& k : fitBlurKernels(passes, 12)) {
      EXPECT_DOUBLE_EQ(k.variance_mm2.r, k.variance_mm2.g);
      EXPECT_DOUBLE_EQ(k.variance_mm2.r, k.variance_mm2.b);
      EXPECT_NEAR(k.radius_mm, 2.5 * std::sqrt(k.variance_mm2.r), 1e-3 * k.radius_mm);
    }
  }
  // Stages grow: one pass must reach the whole profile alone, four share it.
  EXPECT_GT(fitBlurKernels(1, 12)[0].radius_mm, fitBlurKernels(4, 12)[0].radius_mm);
  // --blur-scale scales every distance: variance by its square.
  const auto base = fitBlurKernels(3, 12);
  const auto doubled = fitBlurKernels(3, 12, 2.0f);
  for (std::size_t i = 0; i < base.size(); ++i) {
    EXPECT_NEAR(doubled[i].variance_mm2.r, 4.0 * base[i].variance_mm2.r,
                1e-3 * doubled[i].variance_mm2.r);
    EXPECT_EQ(doubled[i].stage_weight, base[i].stage_weight);
  }
}

TEST(BlurFit, ResidualFallsWithPassesAndIsExactAtFive) {
  // With no blur the fit is a delta: it misplaces all the light the profile scatters beyond
  // its own delta (the 0.0064 mm^2 Gaussian): 1 - (0.233, 0.455, 0.649).
  const glm::dvec3 none = profileFitResidual({});
  EXPECT_NEAR(none.r, 1.0 - 0.233, 1e-6);
  EXPECT_NEAR(none.g, 1.0 - 0.455, 1e-6);
  EXPECT_NEAR(none.b, 1.0 - 0.649, 1e-6);
  glm::dvec3 previous = none;
  for (int passes : {1, 2, 3, 4, 5}) {
    const glm::dvec3 r = profileFitResidual(fitBlurKernels(passes, 12));
    std::printf("[fit] %d passes: max encircled-energy error r %.4f g %.4f b %.4f\n", passes, r.r,
                r.g, r.b);
    for (int c = 0; c < 3; ++c) EXPECT_LT(r[c], previous[c]) << passes << " passes";
    previous = r;
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(profileFitResidual(fitBlurKernels(2, 12))[c], 0.06);
    EXPECT_LT(profileFitResidual(fitBlurKernels(4, 12))[c], 0.005);
    EXPECT_LT(profileFitResidual(fitBlurKernels(5, 12))[c], 0.001);
    EXPECT_LT(profileFitResidual(fitBlurKernels(8, 12))[c], 0.005);
    EXPECT_LT(profileFitResidual(fitBlurKernels(64, 12))[c], 0.005);
  }
}

TEST(BlurFit, ResidualSeesAWrongWeight) {
  // The residual is not a constant of the fit: moving a tenth of red's light from its heaviest
  // stage (the fourth, 0.36) to stage 0 shows up as about a tenth.
  auto kernels = fitBlurKernels(5, 12);
  kernels.front().source_weight.r += 0.1f;
  kernels[3].stage_weight.r -= 0.1f;
  EXPECT_GT(profileFitResidual(kernels).r, 0.08);
}

TEST(BlurFit, ZeroPassesIsNoKernel) {
  EXPECT_TRUE(fitBlurKernels(0, 12).empty());
}

TEST(BlurFit, PassesAreRotatedCopiesOfOnePattern) {
  const auto kernels = fitBlurKernels(3, 12);
  for (std::size_t i = 0; i < kernels[0].taps.size(); ++i) {
    EXPECT_NEAR(glm::length(kernels[0].taps[i]), glm::length(kernels[1].taps[i]), 1e-5f);
  }
  EXPECT_GT(glm::distance(kernels[0].taps[1], kernels[1].taps[1]), 1e-3f);
}

}  // namespace
}  // namespace skin
