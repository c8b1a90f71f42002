#include "passes/blur_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace skin {

const std::array<SkinProfileGaussian, 6>& skinProfile() {
  static const std::array<SkinProfileGaussian, 6> profile = {{
      {0.0064, {0.233, 0.455, 0.649}},
      {0.0484, {0.100, 0.336, 0.344}},
      {0.187, {0.118, 0.198, 0.0}},
      {0.567, {0.113, 0.007, 0.007}},
      {1.99, {0.358, 0.004, 0.0}},
      {7.41, {0.078, 0.0, 0.0}},
  }};
  return profile;
}

glm::dvec3 skinProfileVariance() {
  glm::dvec3 variance(0.0);
  for (const auto& g : skinProfile()) variance += g.weight * g.variance_mm2;
  return variance;
}

glm::dvec3 profileFitResidual(const std::vector<BlurPassKernel>& kernels) {
  constexpr double kPi = 3.14159265358979323846;
  glm::dvec3 variance(0.0);
  for (const auto& k : kernels) variance += k.variance_mm2;
  auto gaussian = [&](double v, double r) {
    return std::exp(-r * r / (2.0 * v)) / (2.0 * kPi * v);
  };
  glm::dvec3 error(0.0), norm(0.0);
  const int steps = 20000;
  const double dr = 20.0 / steps;
  for (int i = 0; i < steps; ++i) {
    const double r = (i + 0.5) * dr;
    const double area = 2.0 * kPi * r * dr;
    for (int c = 0; c < 3; ++c) {
      double profile = 0.0;
      for (const auto& g : skinProfile()) profile += g.weight[c] * gaussian(g.variance_mm2, r);
      // No passes: the light map is used as is, a delta; its L2 distance is the profile's norm.
      const double fit = variance[c] > 0.0 ? gaussian(variance[c], r) : 0.0;
      error[c] += (fit - profile) * (fit - profile) * area;
      norm[c] += profile * profile * area;
    }
  }
  return glm::sqrt(error / norm);
}

std::vector<glm::vec2> poissonDiscTaps(int count, std::uint32_t seed) {
  std::vector<glm::vec2> taps{{0.0f, 0.0f}};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (int k = 0; k < count; ++k) {
    // Best candidate: of many random points, keep the one farthest from those already kept.
    glm::vec2 best{0.0f};
    float best_distance = -1.0f;
    for (int c = 0; c < 64; ++c) {
      glm::vec2 p;
      do {
        p = {unit(rng), unit(rng)};
      } while (glm::dot(p, p) > 1.0f);
      float nearest = 1e9f;
      for (const auto& q : taps) nearest = std::min(nearest, glm::distance(p, q));
      if (nearest > best_distance) {
        best_distance = nearest;
        best = p;
      }
    }
    taps.push_back(best);
  }
  float farthest = 0.0f;
  for (const auto& t : taps) farthest = std::max(farthest, glm::length(t));
  if (farthest > 0.0f) {
    for (auto& t : taps) t /= farthest;
  }
  return taps;
}

glm::dvec3 discreteVariance(const std::vector<glm::vec2>& taps,
                            const std::vector<glm::vec3>& weights, float radius_mm) {
  glm::dvec3 sum_w(0.0);
  glm::dvec3 sum_wr2(0.0);
  for (std::size_t i = 0; i < taps.size(); ++i) {
    const double r2 = static_cast<double>(glm::dot(taps[i], taps[i])) * radius_mm * radius_mm;
    sum_w += glm::dvec3(weights[i]);
    sum_wr2 += glm::dvec3(weights[i]) * r2;
  }
  // Per-axis variance of an isotropic 2-D filter is half its mean squared radius.
  return 0.5 * sum_wr2 / glm::max(sum_w, glm::dvec3(1e-30));
}

namespace {

// Per-axis variance of the taps weighted by exp(-r^2 / 2 sigma^2).
double weightedVariance(const std::vector<glm::vec2>& taps, double radius_mm, double sigma_mm) {
  double sum_w = 0.0, sum_wr2 = 0.0;
  for (const auto& t : taps) {
    const double r2 = static_cast<double>(glm::dot(t, t)) * radius_mm * radius_mm;
    const double w = std::exp(-r2 / (2.0 * sigma_mm * sigma_mm));
    sum_w += w;
    sum_wr2 += w * r2;
  }
  return 0.5 * sum_wr2 / sum_w;
}

// The Gaussian tap-weight sigma that gives the taps exactly `target` per-axis variance;
// weightedVariance grows monotonically with sigma, so bisect (in log space).
double solveSigma(const std::vector<glm::vec2>& taps, double radius_mm, double target) {
  double lo = 1e-4 * radius_mm, hi = 1e4 * radius_mm;
  if (target >= weightedVariance(taps, radius_mm, hi)) return hi;
  for (int i = 0; i < 100; ++i) {
    const double mid = std::sqrt(lo * hi);
    if (weightedVariance(taps, radius_mm, mid) < target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return std::sqrt(lo * hi);
}

}  // namespace

std::vector<BlurPassKernel> fitBlurKernels(int passes, int disc_taps, float radius_scale) {
  std::vector<BlurPassKernel> kernels;
  if (passes <= 0) return kernels;
  const std::vector<glm::vec2> base = poissonDiscTaps(std::max(disc_taps, 1), 0x5eed5u);
  const glm::dvec3 target = skinProfileVariance() / static_cast<double>(passes) *
                            (static_cast<double>(radius_scale) * radius_scale);
  const double widest = std::max({target.r, target.g, target.b});
  const double radius_mm = 2.5 * std::sqrt(widest);
  for (int p = 0; p < passes; ++p) {
    BlurPassKernel kernel;
    kernel.radius_mm = static_cast<float>(radius_mm);
    // Rotate each pass's pattern by the golden angle so repeated passes do not reinforce the
    // same tap directions (the sum of passes approaches an isotropic Gaussian).
    const float angle = 2.39996323f * static_cast<float>(p);
    const float c = std::cos(angle), s = std::sin(angle);
    for (const auto& t : base) kernel.taps.push_back({c * t.x - s * t.y, s * t.x + c * t.y});
    glm::dvec3 sigma;
    for (int ch = 0; ch < 3; ++ch) sigma[ch] = solveSigma(kernel.taps, radius_mm, target[ch]);
    for (const auto& t : kernel.taps) {
      const double r2 = static_cast<double>(glm::dot(t, t)) * radius_mm * radius_mm;
      glm::vec3 w;
      for (int ch = 0; ch < 3; ++ch) {
        w[ch] = static_cast<float>(std::exp(-r2 / (2.0 * sigma[ch] * sigma[ch])));
      }
      kernel.weights.push_back(w);
    }
    // Normalised per channel: the shader divides by the weight it finds anyway, but weights
    // that sum to 1 keep its accumulator within fp16 range on mediump-only GPUs.
    glm::vec3 sum(0.0f);
    for (const auto& w : kernel.weights) sum += w;
    for (auto& w : kernel.weights) w /= sum;
    kernel.variance_mm2 = discreteVariance(kernel.taps, kernel.weights, kernel.radius_mm);
    kernels.push_back(std::move(kernel));
  }
  return kernels;
}

}  // namespace skin
