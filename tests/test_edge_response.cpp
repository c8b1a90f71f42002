// The closed-form edge response and its fit (reference/edge_response.hpp).
#include "reference/edge_response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "scene/skin_profile.hpp"

namespace skin {
namespace {

// Composite Simpson of a vector function on [a, b] with `intervals` (even) pieces.
glm::dvec3 simpson(const std::function<glm::dvec3(double)>& f, double a, double b, int intervals) {
  const double h = (b - a) / intervals;
  glm::dvec3 sum = f(a) + f(b);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + h * i);
  return sum * (h / 3.0);
}

// The edge response computed without Φ: the 2-D radial profile R(r) (skinProfile) integrated
// numerically over the lit half-plane {x' > 0} seen from (x, 0), i.e. ∫_{−∞}^{x} K(t) dt with
// K(t) = ∫ R(√(t² + y²)) dy, both by Simpson's rule, on a grid of `step` mm over [−span, span].
struct NumericEdge {
  double span = 0.0, step = 0.0;
  std::vector<glm::dvec3> e;
  double xAt(std::size_t k) const { return -span + step * static_cast<double>(k); }
};
NumericEdge numericEdge(double span, double step) {
  NumericEdge edge;
  edge.span = span;
  edge.step = step;
  const auto n = static_cast<std::size_t>(std::lround(2.0 * span / step));
  std::vector<glm::dvec3> kernel(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = edge.xAt(k);
    const auto along = [t](double y) { return skinProfile(std::sqrt(t * t + y * y)); };
    // Steps of σ/32 for the narrowest lobe (σ = 0.08 mm) within 1 mm, 0.03 mm beyond.
    kernel[k] = 2.0 * (simpson(along, 0.0, 1.0, 400) + simpson(along, 1.0, 25.0, 800));
  }
  // Simpson over pairs of intervals; odd points get one trapezoid step from the even one before.
  edge.e.assign(n + 1, glm::dvec3(0.0));
  for (std::size_t k = 1; k <= n; ++k) {
    if (k % 2 == 0) {
      edge.e[k] = edge.e[k - 2] + step / 3.0 * (kernel[k - 2] + 4.0 * kernel[k - 1] + kernel[k]);
    } else {
      edge.e[k] = edge.e[k - 1] + 0.5 * step * (kernel[k - 1] + kernel[k]);
    }
  }
  return edge;
}

// Where channel c of a sampled increasing curve crosses `level`, by linear interpolation.
double crossing(const std::vector<double>& x, const std::vector<glm::dvec3>& e, int c,
                double level) {
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    if (e[k][c] < level && e[k + 1][c] >= level) {
      return x[k] + (level - e[k][c]) / (e[k + 1][c] - e[k][c]) * (x[k + 1] - x[k]);
    }
  }
  return std::nan("");
}

TEST(EdgeResponse, IsTheMirroredStepResponseAndOddAboutTheEdge) {
  for (double x : {-6.0, -1.3, -0.2, 0.0, 0.05, 0.7, 4.0}) {
    const glm::dvec3 e = edgeResponse(x);
    const glm::dvec3 mirrored = skinProfileStepResponse(-x);
    const glm::dvec3 opposite = edgeResponse(-x);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(e[c], mirrored[c], 1e-15) << "x " << x << " channel " << c;
      EXPECT_NEAR(e[c] + opposite[c], 1.0, 1e-12) << "x " << x << " channel " << c;
    }
  }
  // Far from the edge: dark and fully lit (each channel's weights sum to 1).
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(edgeResponse(-40.0)[c], 0.0, 1e-12);
    EXPECT_NEAR(edgeResponse(40.0)[c], 1.0, 1e-12);
  }
}

TEST(EdgeResponse, MatchesTheProfileIntegratedNumericallyOverTheLitHalfPlane) {
  const NumericEdge numeric = numericEdge(20.0, 0.005);
  std::vector<double> x(numeric.e.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = numeric.xAt(k);
    const glm::dvec3 model = edgeResponse(x[k]);
    // Simpson's points only: the odd ones carry one trapezoid step's O(step³) error.
    if (k % 2 == 0) {
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(numeric.e[k][c] - model[c]));
    }
  }
  EXPECT_LT(worst, 1e-7);
  // Linear interpolation on the 0.005 mm grid is good to step² / 8 · |E'' / E'| < 5e-5 mm.
  const glm::dvec3 width = edgeWidth1090Mm();
  for (int c = 0; c < 3; ++c) {
    const double numeric_width = crossing(x, numeric.e, c, 0.9) - crossing(x, numeric.e, c, 0.1);
    EXPECT_NEAR(numeric_width, width[c], 1e-4) << "channel " << c;
  }
  // Red scatters furthest, blue least.
  EXPECT_GT(width.r, width.g);
  EXPECT_GT(width.g, width.b);
}

TEST(EdgeResponse, FilteredModelMatchesANumericConvolution) {
  // The unfiltered model on a fine grid, convolved numerically with a Gaussian and then a box:
  // the closed forms (variances add; the box by Ψ = ∫Φ) must agree.
  const EdgeFilter filter{0.3, 0.02};
  const double step = 0.002, span = 20.0;
  const auto n = static_cast<std::size_t>(std::lround(2.0 * span / step));
  const auto xAt = [&](std::ptrdiff_t k) { return -span + step * static_cast<double>(k); };
  std::vector<glm::dvec3> base(n + 1);
  for (std::size_t k = 0; k <= n; ++k) base[k] = edgeResponse(xAt(static_cast<std::ptrdiff_t>(k)));
  const auto clampedBase = [&](std::ptrdiff_t k) {
    if (k < 0) return base.front();
    if (k > static_cast<std::ptrdiff_t>(n)) return base.back();
    return base[static_cast<std::size_t>(k)];
  };
  const double sigma = std::sqrt(filter.variance_mm2);
  const auto reach = static_cast<std::ptrdiff_t>(std::ceil(8.0 * sigma / step));
  const auto half_box = static_cast<std::ptrdiff_t>(std::lround(0.5 * filter.box_width_mm / step));
  double worst = 0.0;
  for (double x : {-3.0, -0.6, -0.2, -0.05, 0.0, 0.1, 0.25, 0.8, 2.5}) {
    const auto centre = static_cast<std::ptrdiff_t>(std::lround((x + span) / step));
    // Box by the trapezoid rule over its width, Gaussian by a normalised discrete sum.
    glm::dvec3 boxed(0.0);
    double box_weight = 0.0;
    for (std::ptrdiff_t b = -half_box; b <= half_box; ++b) {
      const double wb = (b == -half_box || b == half_box) ? 0.5 : 1.0;
      glm::dvec3 blurred(0.0);
      double gauss_weight = 0.0;
      for (std::ptrdiff_t g = -reach; g <= reach; ++g) {
        const double d = step * static_cast<double>(g);
        const double wg = std::exp(-0.5 * d * d / filter.variance_mm2);
        blurred += wg * clampedBase(centre - b - g);
        gauss_weight += wg;
      }
      boxed += wb * blurred / gauss_weight;
      box_weight += wb;
    }
    boxed /= box_weight;
    const glm::dvec3 closed = edgeResponse(x, filter);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(boxed[c] - closed[c]));
  }
  // The discrete convolutions' error at 0.002 mm: O(step² · E'') ≈ 1e-6.
  EXPECT_LT(worst, 2e-5);
  // A filter only widens the edge, and the box alone adds b²/12 of variance to each lobe.
  const glm::dvec3 plain = edgeWidth1090Mm();
  const glm::dvec3 filtered = edgeWidth1090Mm(filter);
  for (int c = 0; c < 3; ++c) EXPECT_GT(filtered[c], plain[c]);
  EXPECT_NEAR(edgeResponse(0.0, filter).g, 0.5, 1e-12);
}

// Synthetic samples: dark + (lit − dark) · model(x − edge), plus uniform noise of ±noise of the
// step, from a fixed linear congruential generator.
struct Synthetic {
  std::vector<double> x;
  std::vector<glm::dvec3> value;
};
Synthetic syntheticEdge(double edge_mm, const glm::dvec3& dark, const glm::dvec3& lit,
                        const EdgeFilter& filter, double noise, double step_mm = 0.05,
                        double span_mm = 12.0) {
  Synthetic s;
  std::uint32_t state = 12345u;
  const auto uniform = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / static_cast<double>(1u << 24) * 2.0 - 1.0;
  };
  for (double x = -span_mm; x <= span_mm + 1e-9; x += step_mm) {
    const glm::dvec3 model = edgeResponse(x - edge_mm, filter);
    glm::dvec3 v = dark + (lit - dark) * model;
    for (int c = 0; c < 3; ++c) v[c] += noise * (lit[c] - dark[c]) * uniform();
    s.x.push_back(x);
    s.value.push_back(v);
  }
  return s;
}

TEST(EdgeFit, RecoversEdgeAndLevelsOfTheModelItself) {
  const glm::dvec3 dark(0.02, 0.03, 0.01), lit(0.7, 0.5, 0.3);
  const Synthetic s = syntheticEdge(0.37, dark, lit, {}, 0.0, 0.02);
  const EdgeFit fit = fitEdge(s.x, s.value);
  EXPECT_NEAR(fit.edge_mm, 0.37, 1e-5);
  const glm::dvec3 model_width = edgeWidth1090Mm();
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(fit.dark[c], dark[c], 1e-6);
    EXPECT_NEAR(fit.lit[c], lit[c], 1e-6);
    EXPECT_LT(fit.max_deviation_percent[c], 1e-4);
    EXPECT_DOUBLE_EQ(fit.model_width_mm[c], model_width[c]);
    // Linear interpolation between samples 0.02 mm apart: step² / 8 · |E'' / E'| per crossing,
    // at most ~0.7 µm (blue, whose 10% and 90% points sit on the σ = 0.08 mm lobe's flanks).
    EXPECT_NEAR(fit.width_mm[c], model_width[c], 0.002) << "channel " << c;
  }
  EXPECT_GT(fit.samples_outside_core, s.x.size() - 26);
}

TEST(EdgeFit, RecoversEdgeThroughAFilterAndNoise) {
  const EdgeFilter filter{0.25, 0.01};
  const glm::dvec3 dark(0.0), lit(1.2, 0.9, 0.8);
  const double noise = 0.001;  // ±0.1% of the step
  const Synthetic s = syntheticEdge(-1.234, dark, lit, filter, noise);
  const EdgeFit fit = fitEdge(s.x, s.value, filter);
  EXPECT_NEAR(fit.edge_mm, -1.234, 0.003);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(fit.dark[c], dark[c], 0.002 * lit[c]);
    EXPECT_NEAR(fit.lit[c], lit[c], 0.002 * lit[c]);
    // The noise itself plus what a slightly wrong fit adds.
    EXPECT_LT(fit.max_deviation_percent[c], 100.0 * noise + 0.1);
    EXPECT_GT(fit.max_deviation_percent[c], 0.5 * 100.0 * noise);
  }
  // Fitted with the wrong (unfiltered) model, the same data deviate visibly at the box's ends.
  const EdgeFit unfiltered = fitEdge(s.x, s.value);
  EXPECT_GT(unfiltered.max_deviation_percent.b, 1.0);
}

TEST(EdgeFit, ReportsAnInjectedBumpOutsideTheCoreOnly) {
  const glm::dvec3 dark(0.0), lit(1.0);
  Synthetic s = syntheticEdge(0.5, dark, lit, {}, 0.0);
  // +2% of the step in green, 3 mm into the lit side; +5% in blue inside the core.
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    const double d = s.x[k] - 0.5;
    s.value[k].g += 0.02 * std::exp(-0.5 * (d - 3.0) * (d - 3.0) / 0.09);
    s.value[k].b += 0.05 * std::exp(-0.5 * (d - 0.05) * (d - 0.05) / 0.0004);
  }
  const EdgeFit fit = fitEdge(s.x, s.value);
  EXPECT_NEAR(fit.edge_mm, 0.5, 0.01);
  // The levels' least squares absorb a little of the bump.
  EXPECT_GT(fit.max_deviation_percent.g, 1.8);
  EXPECT_LT(fit.max_deviation_percent.g, 2.05);
  EXPECT_NEAR(fit.max_deviation_at_mm.g, 3.0, 0.05);
  // The core's bump is left out (at ±0.25 mm its Gaussian is 10σ away). Both bumps pull the
  // shared x₀ by a few µm, and the core takes part in the fit, so red and blue deviate a
  // little, far below the bumps.
  EXPECT_LT(fit.max_deviation_percent.r, 0.1);
  EXPECT_LT(fit.max_deviation_percent.b, 0.1);
}

TEST(EdgeFit, RefusesBadInput) {
  EXPECT_THROW(fitEdge({0.0, 1.0, 2.0, 3.0}, {glm::dvec3(0.0)}), std::invalid_argument);
  EXPECT_THROW(fitEdge({0.0, 1.0}, {glm::dvec3(0.0), glm::dvec3(1.0)}), std::invalid_argument);
  EXPECT_THROW(fitEdge({0.0, 1.0, std::nan(""), 3.0}, std::vector<glm::dvec3>(4, glm::dvec3(1.0))),
               std::invalid_argument);
  EXPECT_THROW(edgeResponseCrossingMm(1.0), std::invalid_argument);
}

}  // namespace
}  // namespace skin
