#include "passes/preintegrated_lut.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "scene/skin_profile.hpp"

namespace skin {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Beyond 6σ a Gaussian is below e^−18 of its peak: nothing an 8- or 16-bit texel can hold.
constexpr double kCutoffSigmas = 6.0;

// One Gaussian of the ring's kernel K at chord distance c (see the header).
double ringKernel(PreintegratedProfile profile, double variance_mm2, double chord_mm) {
  if (profile == PreintegratedProfile::kRadial) return gaussian2d(variance_mm2, chord_mm);
  return std::exp(-chord_mm * chord_mm / (2.0 * variance_mm2)) /
         std::sqrt(2.0 * kPi * variance_mm2);
}

}  // namespace

glm::dvec3 preintegratedDiffuse(double n_dot_l, double radius_mm, int steps_per_gaussian,
                                PreintegratedProfile profile) {
  const double theta = std::acos(std::clamp(n_dot_l, -1.0, 1.0));
  const int n = std::max(2, steps_per_gaussian + (steps_per_gaussian & 1));  // Simpson: even
  glm::dvec3 lit(0.0);
  glm::dvec3 total(0.0);
  for (const SkinProfileGaussian& g : skinProfileGaussians()) {
    // The part of the ring this Gaussian reaches: chord 2r·sin(|x|/2) up to the cutoff.
    const double reach_mm = kCutoffSigmas * std::sqrt(g.variance_mm2);
    const double x_max =
        reach_mm >= 2.0 * radius_mm ? kPi : 2.0 * std::asin(reach_mm / (2.0 * radius_mm));
    const double h = 2.0 * x_max / n;
    double lit_sum = 0.0;
    double total_sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double x = -x_max + k * h;
      const double chord_mm = 2.0 * radius_mm * std::sin(0.5 * x);
      const double kernel = ringKernel(profile, g.variance_mm2, chord_mm);
      const double simpson = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      lit_sum += simpson * std::max(std::cos(theta + x), 0.0) * kernel;
      total_sum += simpson * kernel;
    }
    lit += g.weight * (lit_sum * h / 3.0);
    total += g.weight * (total_sum * h / 3.0);
  }
  glm::dvec3 d(0.0);
  for (int c = 0; c < 3; ++c) d[c] = total[c] > 0.0 ? std::clamp(lit[c] / total[c], 0.0, 1.0) : 0.0;
  return d;
}

PreintegratedLut buildPreintegratedLut(const PreintegratedLutOptions& options) {
  if (options.nl_size < 2 || options.nl_size > 4096) {
    throw std::invalid_argument("preintegrated LUT: nl_size " + std::to_string(options.nl_size) +
                                " is outside 2..4096");
  }
  if (options.curvature_size < 1 || options.curvature_size > 4096) {
    throw std::invalid_argument("preintegrated LUT: curvature_size " +
                                std::to_string(options.curvature_size) + " is outside 1..4096");
  }
  if (!(options.min_radius_mm > 0.0) || !(options.max_radius_mm >= options.min_radius_mm) ||
      !std::isfinite(options.max_radius_mm)) {
    throw std::invalid_argument(
        "preintegrated LUT: radii must satisfy 0 < min_radius_mm <= max_radius_mm < inf (got " +
        std::to_string(options.min_radius_mm) + ", " + std::to_string(options.max_radius_mm) + ")");
  }
  if (options.steps_per_gaussian < 2) {
    throw std::invalid_argument("preintegrated LUT: steps_per_gaussian must be at least 2");
  }
  PreintegratedLut lut;
  lut.width = options.nl_size;
  lut.height = options.curvature_size;
  lut.min_curvature_per_mm = 1.0 / options.max_radius_mm;
  lut.max_curvature_per_mm = 1.0 / options.min_radius_mm;
  lut.rgba.resize(static_cast<std::size_t>(lut.width) * lut.height * 4);
  for (int y = 0; y < lut.height; ++y) {
    const double radius_mm = 1.0 / lut.curvatureAt(y);
    for (int x = 0; x < lut.width; ++x) {
      const glm::dvec3 d = preintegratedDiffuse(lut.nDotLAt(x), radius_mm,
                                                options.steps_per_gaussian, options.profile);
      float* texel = &lut.rgba[(static_cast<std::size_t>(y) * lut.width + x) * 4];
      texel[0] = static_cast<float>(d.r);
      texel[1] = static_cast<float>(d.g);
      texel[2] = static_cast<float>(d.b);
      texel[3] = 1.0f;
    }
  }
  return lut;
}

glm::vec3 PreintegratedLut::texel(int x, int y) const {
  const float* t = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
  return {t[0], t[1], t[2]};
}

double PreintegratedLut::nDotLAt(int x) const {
  return (x + 0.5) / width * 2.0 - 1.0;
}

double PreintegratedLut::curvatureAt(int y) const {
  // One row holds the whole range at its centre; otherwise rows span it end to end, so the
  // flattest and the most curved rings are both exact texels.
  const double t = height == 1 ? 0.0 : static_cast<double>(y) / (height - 1);
  return min_curvature_per_mm + t * (max_curvature_per_mm - min_curvature_per_mm);
}

std::vector<std::uint8_t> PreintegratedLut::toRgba8() const {
  std::vector<std::uint8_t> out(rgba.size());
  for (std::size_t i = 0; i < rgba.size(); ++i) {
    out[i] = static_cast<std::uint8_t>(std::lround(std::clamp(rgba[i], 0.0f, 1.0f) * 255.0f));
  }
  return out;
}

std::vector<std::uint16_t> PreintegratedLut::toRgba16f() const {
  std::vector<std::uint16_t> out(rgba.size());
  for (std::size_t i = 0; i < rgba.size(); ++i) out[i] = floatToHalf(rgba[i]);
  return out;
}

std::uint16_t floatToHalf(float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  const std::uint32_t sign = (bits >> 16) & 0x8000u;
  const std::uint32_t exponent = (bits >> 23) & 0xffu;
  std::uint32_t mantissa = bits & 0x7fffffu;
  if (exponent == 0xffu) {  // Inf stays Inf; NaN stays a (quiet) NaN
    return static_cast<std::uint16_t>(sign | 0x7c00u | (mantissa ? 0x200u : 0u));
  }
  const int e = static_cast<int>(exponent) - 127 + 15;
  if (e >= 31) return static_cast<std::uint16_t>(sign | 0x7c00u);  // overflow
  if (e <= 0) {
    // Subnormal half (or zero): shift the mantissa with its implicit bit into place.
    if (e < -10) return static_cast<std::uint16_t>(sign);
    mantissa |= 0x800000u;
    const int shift = 14 - e;
    std::uint32_t half = mantissa >> shift;
    const std::uint32_t rest = mantissa & ((1u << shift) - 1u);
    const std::uint32_t halfway = 1u << (shift - 1);
    if (rest > halfway || (rest == halfway && (half & 1u))) ++half;
    return static_cast<std::uint16_t>(sign | half);
  }
  std::uint32_t half = (static_cast<std::uint32_t>(e) << 10) | (mantissa >> 13);
  const std::uint32_t rest = mantissa & 0x1fffu;
  if (rest > 0x1000u || (rest == 0x1000u && (half & 1u))) ++half;  // may carry into Inf: right
  return static_cast<std::uint16_t>(sign | half);
}

}  // namespace skin
