// The numbers behind the Poisson-disc blur: profile, taps, and the fit of passes to profile.
#include <gtest/gtest.h>

#include <cstdio>

#include "passes/blur_kernel.hpp"

namespace skin {
namespace {

TEST(SkinProfile, EachChannelsWeightsSumToOne) {
  glm::dvec3 sum(0.0);
  for (const auto& g : skinProfile()) sum += g.weight;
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

TEST(BlurFit, PassVariancesAddUpToTheProfilesVariance) {
  for (int passes : {1, 2, 4, 8}) {
    const auto kernels = fitBlurKernels(passes, 12);
    ASSERT_EQ(kernels.size(), static_cast<std::size_t>(passes));
    glm::dvec3 total(0.0);
    for (const auto& k : kernels) total += k.variance_mm2;
    const glm::dvec3 profile = skinProfileVariance();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(total[c], profile[c], 1e-3 * profile[c]) << passes;
  }
}

TEST(BlurFit, MorePassesMeanSmallerRadii) {
  EXPECT_GT(fitBlurKernels(1, 12)[0].radius_mm, fitBlurKernels(4, 12)[0].radius_mm);
  // Radius covers 2.5 sigma of red: sqrt(1.38286 / 4) * 2.5 = 1.4699 mm.
  EXPECT_NEAR(fitBlurKernels(4, 12)[0].radius_mm, 1.4699f, 1e-3f);
}

TEST(BlurFit, ResidualAgainstTheProfileIsReportedAndBounded) {
  // Variance matching gives the same residual for any pass count (the sum is one Gaussian);
  // it is well below the "no blur at all" case, whose residual is 1 by definition.
  const glm::dvec3 one = profileFitResidual(fitBlurKernels(1, 12));
  const glm::dvec3 four = profileFitResidual(fitBlurKernels(4, 12));
  std::printf("[fit] residual r %.3f g %.3f b %.3f\n", one.r, one.g, one.b);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(one[c], 0.0);
    EXPECT_LT(one[c], 1.0);
    EXPECT_NEAR(one[c], four[c], 0.02);
  }
  EXPECT_EQ(profileFitResidual({}), glm::dvec3(1.0));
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
