// The numbers behind the Poisson-disc blur (paper step 3): the tap pattern, the skin
// diffusion profile it approximates, and the per-pass radii and weights fitted to it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace skin {

// d'Eon & Luebke's six-Gaussian fit of the skin diffusion profile (GPU Gems 3, ch. 14):
// variance per axis in mm^2 and RGB weight of each Gaussian; each channel's weights sum to 1.
struct SkinProfileGaussian {
  double variance_mm2;
  glm::dvec3 weight;
};
const std::array<SkinProfileGaussian, 6>& skinProfile();
// Variance per axis of the whole profile, per channel: sum of weight * variance.
glm::dvec3 skinProfileVariance();

// `count` taps in the unit disc: tap 0 is the centre, the rest a best-candidate (Mitchell)
// Poisson-disc pattern, deterministic for a seed, scaled so the farthest tap lies on the rim.
std::vector<glm::vec2> poissonDiscTaps(int count, std::uint32_t seed);

struct BlurPassKernel {
  float radius_mm = 0.0f;          // disc radius at kernel multiplier 1
  std::vector<glm::vec2> taps;     // unit disc, rotated per pass to break up structure
  std::vector<glm::vec3> weights;  // per tap, per channel; each channel sums to 1
  glm::dvec3 variance_mm2{0.0};    // per-axis variance of this pass's discrete filter
};

// Per-pass kernels for `passes` passes with `disc_taps` taps on the disc (plus the centre).
// Fit: each pass gets 1/passes of the profile's per-channel variance, so the passes convolve
// to the profile's variance in every channel (variances add under convolution); the disc
// radius covers 2.5 sigma of the widest (red) channel and each channel's Gaussian tap weights
// are solved so the discrete filter has exactly its target variance.
std::vector<BlurPassKernel> fitBlurKernels(int passes, int disc_taps, float radius_scale = 1.0f);

// How well K passes approximate the profile: the passes convolve to (nearly) a Gaussian of the
// summed per-channel variance, compared with the six-Gaussian profile R as the relative L2
// error over the plane, sqrt(∫(G - R)² dA / ∫R² dA), per channel. The radially symmetric
// integrals are evaluated numerically on r in [0, 20] mm. A single Gaussian cannot follow both
// the sharp core and the long red tail, so this is the price of the cheap filter.
glm::dvec3 profileFitResidual(const std::vector<BlurPassKernel>& kernels);

// Per-axis variance (mm^2) of a discrete, normalised filter with these taps and weights.
glm::dvec3 discreteVariance(const std::vector<glm::vec2>& taps,
                            const std::vector<glm::vec3>& weights, float radius_mm);

}  // namespace skin
