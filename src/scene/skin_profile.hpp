// The skin diffusion profile R(r) as a sum of six Gaussians: d'Eon & Luebke's fit to a
// three-layer skin model (GPU Gems 3, ch. 14, table 14-1). The one copy of the table: the blur
// fit (passes/blur_kernel), the pre-integrated LUT (passes/preintegrated_lut) and the CPU
// reference (reference/surface_diffusion) all read it here. Each Gaussian is normalised in 2-D,
// G(v, r) = exp(-r² / 2v) / (2πv), with v the variance per axis, and each channel's weights sum
// to 1, so the profile spreads light without gaining or losing any. Distances in millimetres.
#pragma once

#include <array>
#include <cmath>

#include <glm/glm.hpp>

namespace skin {

struct SkinProfileGaussian {
  double variance_mm2;  // per axis
  glm::dvec3 weight;    // RGB
};

inline const std::array<SkinProfileGaussian, 6>& skinProfileGaussians() {
  static const std::array<SkinProfileGaussian, 6> kGaussians = {{
      {0.0064, {0.233, 0.455, 0.649}},
      {0.0484, {0.100, 0.336, 0.344}},
      {0.187, {0.118, 0.198, 0.0}},
      {0.567, {0.113, 0.007, 0.007}},
      {1.99, {0.358, 0.004, 0.0}},
      {7.41, {0.078, 0.0, 0.0}},
  }};
  return kGaussians;
}

// Variance per axis of the whole profile, per channel: Σ w_i v_i.
inline glm::dvec3 skinProfileVariance() {
  glm::dvec3 variance(0.0);
  for (const SkinProfileGaussian& g : skinProfileGaussians()) variance += g.weight * g.variance_mm2;
  return variance;
}

// G(v, r): the 2-D normalised Gaussian, per mm².
inline double gaussian2d(double variance_mm2, double r_mm) {
  constexpr double kPi = 3.14159265358979323846;
  return std::exp(-r_mm * r_mm / (2.0 * variance_mm2)) / (2.0 * kPi * variance_mm2);
}

// R(r) = Σ w_i G(v_i, r), per mm².
inline glm::dvec3 skinProfile(double r_mm) {
  glm::dvec3 sum(0.0);
  for (const SkinProfileGaussian& g : skinProfileGaussians()) {
    sum += g.weight * gaussian2d(g.variance_mm2, r_mm);
  }
  return sum;
}

// The profile's answer to an irradiance step on an infinite plane, E = 1 for x < 0 and 0 for
// x > 0: each 2-D Gaussian integrates over the lit half-plane to Φ(-x/σ), so the response is
// Σ w_i · erfc(x / (σ_i √2)) / 2.
inline glm::dvec3 skinProfileStepResponse(double x_mm) {
  glm::dvec3 sum(0.0);
  for (const SkinProfileGaussian& g : skinProfileGaussians()) {
    sum += g.weight * (0.5 * std::erfc(x_mm / std::sqrt(2.0 * g.variance_mm2)));
  }
  return sum;
}

}  // namespace skin
