// The numbers behind the Poisson-disc blur (paper step 3): the tap pattern and the per-pass
// radii and weights fitted to the skin diffusion profile (scene/skin_profile.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/skin_profile.hpp"

namespace skin {

// `count` taps in the unit disc: tap 0 is the centre, the rest a best-candidate (Mitchell)
// Poisson-disc pattern, deterministic for a seed, scaled so the farthest tap lies on the rim.
std::vector<glm::vec2> poissonDiscTaps(int count, std::uint32_t seed);

// `count` taps in the unit disc: tap 0 is the centre, tap k (1-based) at radius sqrt((k - 1/2) /
// count) and k times the golden angle (Vogel's sunflower), scaled so the last lies on the rim.
// Even in area and in angle, so its projection on a line is nearly the same for every line: the
// blur's passes use it (see fitBlurKernels).
std::vector<glm::vec2> sunflowerDiscTaps(int count);

struct BlurPassKernel {
  float radius_mm = 0.0f;          // disc radius at kernel multiplier 1
  std::vector<glm::vec2> taps;     // unit disc, rotated per pass to break up structure
  std::vector<glm::vec3> weights;  // per tap, per channel; each channel sums to 1
  glm::dvec3 variance_mm2{0.0};    // per-axis variance this pass adds (its discrete filter)
  // d'Eon's combination: the diffuse light is a weighted sum of the blur stages, stage 0 being
  // the unblurred irradiance and stage k the result of pass k. `stage_weight` weighs this
  // pass's result; `source_weight` weighs the pass's input and is non-zero on the first pass
  // only (stage 0). Per channel, all stage weights together sum to 1: energy is conserved.
  glm::vec3 stage_weight{1.0f};
  glm::vec3 source_weight{0.0f};
};

// Per-pass kernels for `passes` passes with `disc_taps` taps on the disc (plus the centre).
// The fit (d'Eon & Luebke's sum of Gaussians, built from repeated passes): the stages have
// cumulative variances V_1 < ... < V_K (stage 0 is a delta); with the variances fixed, the
// per-channel stage weights are the non-negative least-squares fit of the profile's encircled
// energy E(r) = share of the scattered light within r of the entry point, sampled on a log
// scale from 0.01 to 40 mm, with two constraint rows: the weights sum to 1 (energy) and the
// weighted variances equal the profile's (mean squared distance light travels). The profile's
// Gaussians of variance <= 0.01 mm^2 count as a delta, as in the CPU reference. For K <= 5 the
// variances are optimised by coordinate descent in log space on the same cost; more passes use
// a geometric ladder from 0.0484 to 7.41 mm^2, the profile's own range (at five passes the
// optimum is already exact to 0.05%; extra passes would only drift). Each pass
// adds V_k - V_(k-1) with Gaussian tap weights solved so the discrete filter has exactly that
// variance, on a disc of 2.5 sigma; the taps are sunflowerDiscTaps(disc_taps), rotated by the
// golden angle per pass (an edge's width then hardly depends on its direction). The same blur
// serves all channels; the colour of skin's scattering lives in the weights. `radius_scale` scales
// every distance of the profile.
std::vector<BlurPassKernel> fitBlurKernels(int passes, int disc_taps, float radius_scale = 1.0f);

// How well K passes, combined with their stage weights, approximate the profile: the largest
// error of the encircled energy, max over r of |E_fit(r) - E_profile(r)|, per channel, as a
// share of all scattered light (0: exact). With no blur the fit is a delta and misplaces all
// the light the profile scatters beyond its own delta: 0.767, 0.545, 0.351 for r, g, b. Uses
// the kernels' discrete variances and weights, so a mis-set weight shows.
glm::dvec3 profileFitResidual(const std::vector<BlurPassKernel>& kernels);

// The blur across a straight edge that runs along the light map's v axis, computed on the CPU
// as shaders_es/poisson_blur.frag computes it: `stage0` holds the unblurred light at the texel
// centres of one row (u), `mm_per_texel` apart; the light map is constant along v, so each
// pass's bilinear lookups at taps[i] * radius_mm reduce to linear interpolation along u at
// taps[i].x * radius_mm, clamped at the row's ends. Per-channel tap weights are normalised;
// the result is the stage sum (source_weight * stage 0 + sum of stage_weight * stage k) per
// channel at the same texel centres: what the combined light map holds across a shadow edge.
std::vector<glm::dvec3> blurLightMapRow(const std::vector<BlurPassKernel>& kernels,
                                        const std::vector<double>& stage0, double mm_per_texel);

// Per-axis variance (mm^2) of a discrete, normalised filter with these taps and weights.
glm::dvec3 discreteVariance(const std::vector<glm::vec2>& taps,
                            const std::vector<glm::vec3>& weights, float radius_mm);

}  // namespace skin
