// The numbers behind the Poisson-disc blur: profile, taps, and the fit of passes to profile.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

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

// --- The blur across a straight shadow edge (issue 13: the bench's builtin:slab) -------------
//
// The closed form (reference/edge_response.hpp, restated here: this test links the render
// layer only): E(x) = sum_i w_i Phi(x / sigma_i), convolved with the shadow PCF's box of width
// b, (Phi(./s) * box_b)(x) = (s / b) [Psi((x + b/2) / s) - Psi((x - b/2) / s)], Psi(z) = z Phi(z)
// + phi(z). Lit side x > 0.
constexpr double kPcfBoxMm = 0.23;  // the slab's shadow ramp at the bench's shadow map

double filteredEdgeModel(int channel, double x_mm) {
  auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  auto psi = [&](double z) { return z * cdf(z) + std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI); };
  double e = 0.0;
  for (const auto& g : skinProfileGaussians()) {
    const double s = std::sqrt(g.variance_mm2), b = kPcfBoxMm;
    e += g.weight[channel] * (s / b) * (psi((x_mm + b / 2) / s) - psi((x_mm - b / 2) / s));
  }
  return e;
}

struct SimulatedEdge {
  glm::dvec3 width_mm{0.0};  // 10-90% of the simulated light map
  glm::dvec3 model_width_mm{0.0};
  glm::dvec3 max_deviation_percent{0.0};  // outside +-0.25 mm of the fitted edge
};

// The combined light map across the slab's edge at texel centres `texel_mm` apart (the edge on
// a texel boundary, as at the bench's 1024 map), the irradiance a box ramp; the edge position
// fitted by least squares (the blur's taps are not symmetric, so it may move a little), widths
// from linear interpolation between texel centres, as the bench's fitEdge does.
SimulatedEdge simulateEdge(const std::vector<BlurPassKernel>& kernels, double texel_mm) {
  const int n = 2 * static_cast<int>(std::ceil(40.0 / texel_mm));
  std::vector<double> x(n), stage0(n);
  for (int j = 0; j < n; ++j) {
    x[j] = (j + 0.5 - n / 2) * texel_mm;
    stage0[j] = std::clamp(x[j] / kPcfBoxMm + 0.5, 0.0, 1.0);
  }
  const std::vector<glm::dvec3> light = blurLightMapRow(kernels, stage0, texel_mm);
  auto cost = [&](double x0) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      for (int c = 0; c < 3; ++c) {
        const double d = light[j][c] - filteredEdgeModel(c, x[j] - x0);
        sum += d * d;
      }
    }
    return sum;
  };
  double lo = -0.5 * texel_mm, hi = 0.5 * texel_mm;
  for (int i = 0; i < 60; ++i) {
    const double a = lo + (hi - lo) * 0.382, b = lo + (hi - lo) * 0.618;
    if (cost(a) < cost(b)) {
      hi = b;
    } else {
      lo = a;
    }
  }
  const double x0 = 0.5 * (lo + hi);
  SimulatedEdge out;
  for (int c = 0; c < 3; ++c) {
    auto crossing = [&](const std::vector<double>& xs, const std::vector<double>& v, double level) {
      for (std::size_t j = 1; j < xs.size(); ++j) {
        if (v[j - 1] < level && v[j] >= level)
          return xs[j - 1] + (xs[j] - xs[j - 1]) * (level - v[j - 1]) / (v[j] - v[j - 1]);
      }
      return std::nan("");
    };
    std::vector<double> v(n);
    for (int j = 0; j < n; ++j) v[j] = light[j][c];
    out.width_mm[c] = crossing(x, v, 0.9) - crossing(x, v, 0.1);
    static const glm::dvec3 model_width = [&] {
      std::vector<double> fine_x;
      glm::dvec3 w;
      for (double xm = -20.0; xm <= 20.0; xm += 1e-3) fine_x.push_back(xm);
      for (int m = 0; m < 3; ++m) {
        std::vector<double> fine_model;
        for (double xm : fine_x) fine_model.push_back(filteredEdgeModel(m, xm));
        w[m] = crossing(fine_x, fine_model, 0.9) - crossing(fine_x, fine_model, 0.1);
      }
      return w;
    }();
    out.model_width_mm[c] = model_width[c];
    for (int j = 0; j < n; ++j) {
      if (std::abs(x[j] - x0) <= 0.25) continue;
      out.max_deviation_percent[c] =
          std::max(out.max_deviation_percent[c],
                   100.0 * std::abs(light[j][c] - filteredEdgeModel(c, x[j] - x0)));
    }
  }
  return out;
}

std::vector<BlurPassKernel> rotated(std::vector<BlurPassKernel> kernels, double angle_rad) {
  const float c = static_cast<float>(std::cos(angle_rad)),
              s = static_cast<float>(std::sin(angle_rad));
  for (auto& k : kernels) {
    for (auto& t : k.taps) t = {c * t.x - s * t.y, s * t.x + c * t.y};
  }
  return kernels;
}

TEST(BlurEdge, WithoutPassesTheWidthIsTheSampledRamps) {
  // No passes: the light map is the PCF ramp itself, sampled at texel centres +-0.0585 mm,
  // +-0.1755 mm about the edge; a known answer for the simulation's plumbing (fit, crossings).
  const SimulatedEdge e = simulateEdge({}, 0.117);
  // The texels about the edge hold 0.246 and 0.754, the next ones 0 and 1: the data crosses 0.1
  // between 0 at -0.1755 mm and 0.246 at -0.0585 mm, and 0.9 symmetrically.
  const double lower = 0.5 - 0.0585 / kPcfBoxMm;
  const double x10 = -0.1755 + 0.117 * 0.1 / lower;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.width_mm[c], -2.0 * x10, 1e-6) << c;
}

struct EdgeCase {
  int passes, taps;
  double max_red_deviation_percent;  // measured (this simulation) + margin, see below
};

TEST(BlurEdge, FittedStagesReproduceTheProfilesEdgeWidthAtTheLightMapsResolution) {
  // The bench's presets' shapes at the 1024 light map's 0.117 mm texels. Measured with the
  // sunflower taps (red max deviation outside +-0.25 mm): 2 x 8 6.45%, 2 x 12 4.22%, 3 x 12
  // 1.46%, 4 x 12 1.10% (with the best-candidate Poisson taps: 13.3, 4.7, 3.7, 2.8%); bounds
  // about 15% above.
  for (const EdgeCase& k :
       {EdgeCase{2, 8, 7.5}, EdgeCase{2, 12, 5.0}, EdgeCase{3, 12, 1.7}, EdgeCase{4, 12, 1.3}}) {
    const SimulatedEdge e = simulateEdge(fitBlurKernels(k.passes, k.taps), 0.117);
    std::printf(
        "[edge] %d x %d: width r %.3f g %.3f (model %.3f %.3f), max deviation r %.2f%% "
        "g %.2f%%\n",
        k.passes, k.taps, e.width_mm.r, e.width_mm.g, e.model_width_mm.r, e.model_width_mm.g,
        e.max_deviation_percent.r, e.max_deviation_percent.g);
    for (int c = 0; c < 2; ++c) {
      EXPECT_NEAR(e.width_mm[c], e.model_width_mm[c], 0.10 * e.model_width_mm[c])
          << k.passes << " x " << k.taps << ", channel " << c;
    }
    EXPECT_LT(e.max_deviation_percent.r, k.max_red_deviation_percent)
        << k.passes << " x " << k.taps;
    EXPECT_LT(e.max_deviation_percent.g, 2.0) << k.passes << " x " << k.taps;
  }
}

TEST(BlurEdge, ThreeAndFourPassEdgesHardlyDependOnTheEdgesDirection) {
  // Every direction of edge, not only the slab's: the stages' projections must be near
  // isotropic. Measured over 0-180 degrees in 5 degree steps: 3 x 12 red -6.8..+6.3%, green
  // -1.9..+7.4%; 4 x 12 red -3.1..+6.0%, green -0.3..+7.2% (the best-candidate Poisson taps gave
  // 3 x 12 red -10.6..+20.2%). Two passes are not: one wide pass of a dozen taps is a staircase
  // across some edges (2 x 12 red -5..+38%), which no choice of weights removes.
  for (int passes : {3, 4}) {
    const auto kernels = fitBlurKernels(passes, 12);
    for (int degrees = 0; degrees < 180; degrees += 15) {
      const SimulatedEdge e = simulateEdge(rotated(kernels, degrees * M_PI / 180.0), 0.117);
      for (int c = 0; c < 2; ++c) {
        EXPECT_NEAR(e.width_mm[c], e.model_width_mm[c], 0.09 * e.model_width_mm[c])
            << passes << " passes, " << degrees << " degrees, channel " << c;
      }
    }
  }
}

}  // namespace
}  // namespace skin
