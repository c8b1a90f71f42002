// The skin profile table that the blur fit, the pre-integrated LUT and the CPU reference share,
// checked against d'Eon & Luebke's published fit (GPU Gems 3, ch. 14, table 14-1), typed in
// again here from the book so that a changed digit in scene/skin_profile.hpp shows.
#include <gtest/gtest.h>

#include <array>

#include "scene/skin_profile.hpp"

namespace skin {
namespace {

struct PublishedGaussian {
  double variance_mm2;
  double red, green, blue;
};

// Table 14-1: variance (mm²) and the red, green, blue weight of each Gaussian.
constexpr std::array<PublishedGaussian, 6> kTable14_1 = {{
    {0.0064, 0.233, 0.455, 0.649},
    {0.0484, 0.100, 0.336, 0.344},
    {0.187, 0.118, 0.198, 0.0},
    {0.567, 0.113, 0.0070, 0.007},
    {1.99, 0.358, 0.004, 0.0},
    {7.41, 0.078, 0.0, 0.0},
}};

TEST(SkinProfileTable, MatchesDEonAndLuebkesTable14_1) {
  const auto& gaussians = skinProfileGaussians();
  ASSERT_EQ(gaussians.size(), kTable14_1.size());
  for (std::size_t i = 0; i < gaussians.size(); ++i) {
    SCOPED_TRACE("Gaussian " + std::to_string(i));
    EXPECT_DOUBLE_EQ(gaussians[i].variance_mm2, kTable14_1[i].variance_mm2);
    EXPECT_DOUBLE_EQ(gaussians[i].weight.r, kTable14_1[i].red);
    EXPECT_DOUBLE_EQ(gaussians[i].weight.g, kTable14_1[i].green);
    EXPECT_DOUBLE_EQ(gaussians[i].weight.b, kTable14_1[i].blue);
  }
}

TEST(SkinProfileTable, VariancesGrowAndAreAllPositive) {
  const auto& gaussians = skinProfileGaussians();
  EXPECT_GT(gaussians.front().variance_mm2, 0.0);
  for (std::size_t i = 1; i < gaussians.size(); ++i) {
    EXPECT_GT(gaussians[i].variance_mm2, gaussians[i - 1].variance_mm2) << "Gaussian " << i;
  }
}

TEST(SkinProfileTable, EachChannelsWeightsSumToOne) {
  // The published weights are rounded to three digits; they still sum to 1.000 per channel.
  glm::dvec3 sum(0.0);
  for (const SkinProfileGaussian& g : skinProfileGaussians()) {
    EXPECT_GE(glm::min(g.weight.r, glm::min(g.weight.g, g.weight.b)), 0.0);
    sum += g.weight;
  }
  EXPECT_NEAR(sum.r, 1.0, 1e-9);
  EXPECT_NEAR(sum.g, 1.0, 1e-9);
  EXPECT_NEAR(sum.b, 1.0, 1e-9);
}

TEST(SkinProfileTable, ProfileIsTheWeightedSumOfNormalisedGaussians) {
  // At r = 0 each 2-D Gaussian is 1 / (2πv): R(0) = Σ w_i / (2π v_i), by hand from the table.
  constexpr double kPi = 3.14159265358979323846;
  glm::dvec3 expected(0.0);
  for (const PublishedGaussian& g : kTable14_1) {
    expected += glm::dvec3(g.red, g.green, g.blue) / (2.0 * kPi * g.variance_mm2);
  }
  const glm::dvec3 at_centre = skinProfile(0.0);
  EXPECT_NEAR(at_centre.r, expected.r, 1e-9 * expected.r);
  EXPECT_NEAR(at_centre.g, expected.g, 1e-9 * expected.g);
  EXPECT_NEAR(at_centre.b, expected.b, 1e-9 * expected.b);
  // The step response is 1/2 at the edge in every channel (half of each Gaussian is lit).
  const glm::dvec3 at_edge = skinProfileStepResponse(0.0);
  EXPECT_NEAR(at_edge.r, 0.5, 1e-12);
  EXPECT_NEAR(at_edge.g, 0.5, 1e-12);
  EXPECT_NEAR(at_edge.b, 0.5, 1e-12);
}

}  // namespace
}  // namespace skin
