// Penner & Borshukov's pre-integrated skin diffusion (GPU Pro 2, 2011): the skin profile
// integrated once, on the CPU, around a ring of radius r lit from angle θ, so a shader can look
// diffuse scattering up by (N·L, curvature 1/r) instead of blurring a light map. Built from the
// same six Gaussians as the Poisson blur (skinProfileGaussians() in scene/skin_profile.hpp), so
// the two techniques differ only in how they apply the profile.
//
//   D(θ, r) = ∫_{−π}^{π} max(cos(θ + x), 0) · K(2r·sin(x/2)) dx / ∫_{−π}^{π} K(2r·sin(x/2)) dx
//
// per RGB channel, K the kernel at the chord distance between two points of the ring. The
// integral runs over the full circle: light that enters on the far side of a small radius
// (an ear's rim) scatters round to the unlit side.
//
// Which K (PreintegratedProfile, config/render_settings.hpp):
//   kLineIntegrated  K(c) = Σ w_i · exp(−c²/2v_i) / √(2πv_i)
//   kRadial          K(c) = R(c) = Σ w_i · exp(−c²/2v_i) / (2πv_i)
// The ring stands for a locally cylindrical surface: skin curved across the ring, straight along
// its axis z. Light from a point at (x, z) reaches the ring's point through R(√(c² + z²)), and
// since each Gaussian separates, ∫ R(√(c² + z²)) dz is the line-integrated K exactly — so
// kLineIntegrated is D of the whole 2-D profile over a cylinder. kRadial (the paper's formula and
// this LUT's first kernel) drops that integral over z; after normalisation it weights Gaussian i
// by w_i/(2πv_i) instead of w_i/√(2πv_i), i.e. each lobe down by √(2πv_i), the wide ones most;
// that under-lights red past the terminator (N·L = 0, r = 10 mm: red 0.0098 radial, 0.036
// line-integrated).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "config/render_settings.hpp"

namespace skin {

struct PreintegratedLutOptions {
  // Columns: N·L from −1 (u = 0) to +1 (u = 1), texel centres. Bilinear filtering rounds the
  // kink of max(N·L, 0) off by a quarter column (0.004 in D at 128 columns), as much as green's
  // and blue's whole wrap on a 15 mm sphere; 256 halves that (the sphere test: green's
  // scattering error 1.03 at 128, 0.43 at 256, 0.30 at 512).
  int nl_size = 256;
  int curvature_size = 64;       // rows: curvature 1/r, linear, from 1/max_radius (v = 0) up
  double min_radius_mm = 1.0;    // the most curved ring (v = 1): an ear's rim, a nostril
  double max_radius_mm = 100.0;  // the flattest (v = 0): cheek, forehead
  // Integration points per Gaussian over its part of the circle (Simpson's rule). Each
  // Gaussian gets its own step, so the narrowest one (σ = 0.08 mm) is resolved on a 100 mm
  // ring without millions of steps for the widest. 128 keeps start-up near 0.6 s with the
  // 256 columns above; eight times the points changes no texel by more than 1e-3.
  int steps_per_gaussian = 128;
  PreintegratedProfile profile = PreintegratedProfile::kLineIntegrated;
};

// D(θ, r) for θ = acos(n_dot_l): the fraction of max(N·L, 0) a ring of radius r returns,
// per channel. Every channel lies in [0, 1]; flat skin (r → ∞) gives max(N·L, 0).
glm::dvec3 preintegratedDiffuse(
    double n_dot_l, double radius_mm, int steps_per_gaussian = 128,
    PreintegratedProfile profile = PreintegratedProfile::kLineIntegrated);

struct PreintegratedLut {
  int width = 0;   // nl_size
  int height = 0;  // curvature_size
  // The row mapping a shader needs: v = (1/r − min_curvature) / (max_curvature − min_curvature),
  // curvatures in 1/mm; u = N·L · 0.5 + 0.5.
  double min_curvature_per_mm = 0.0;
  double max_curvature_per_mm = 0.0;
  std::vector<float> rgba;  // linear, alpha 1; row 0 is v = 0 (flattest), as GL uploads it

  glm::vec3 texel(int x, int y) const;
  // The N·L and curvature (1/mm) at texel (x, y)'s centre.
  double nDotLAt(int x) const;
  double curvatureAt(int y) const;
  std::vector<std::uint8_t> toRgba8() const;     // linear values × 255, rounded
  std::vector<std::uint16_t> toRgba16f() const;  // IEEE half floats, round to nearest even
};

// Throws std::invalid_argument naming the option when a size or radius is out of range.
PreintegratedLut buildPreintegratedLut(const PreintegratedLutOptions& options = {});

// Float → IEEE 754 half, round to nearest even, with overflow to ±Inf and subnormals.
std::uint16_t floatToHalf(float value);

}  // namespace skin
