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

// Per-axis variance (mm^2) that reading texels `spacing_mm` apart with linear (bilinear)
// interpolation adds, averaged over where the reading point falls between two texels: at
// fraction f of the way from one to the next the weights 1 - f and f sit f h and (1 - f) h
// from the point, so the read's own second moment is (1 - f) f^2 h^2 + f (1 - f)^2 h^2 =
// f (1 - f) h^2, whose mean over f in [0, 1] is h^2 / 6 (the tent's second moment). It applies
// to every bilinear tap of a pass and to the final pass's read-back of a stage. 0 for 0.
double bilinearReconstructionVariance(double spacing_mm);
// Per-axis variance (mm^2) that coverage-weighted 2x downsampling (DownsamplePass, 2x2 means)
// adds going from texels `from_mm` apart to `to_mm` apart (to = from * 2^L): each step
// averages two texels h/2 either side of the new centre, h^2 / 4, and over L steps from h0
// that sums to h0^2 (4^L - 1) / 12 = (to^2 - from^2) / 12. 0 when to <= from.
double downsampleVariance(double from_mm, double to_mm);

// The fit for stages at levels: `stage_spacing_mm[s]`, s = 0..passes, is the texel spacing
// (mm per texel at kernel multiplier 1) stage s lives at: [0] the base the irradiance is
// rendered at, [k] the level pass k writes. The GPU path this models (blurLightMapRowStages):
// pass k's source, stage k - 1, is downsampled to pass k's level when that is coarser (adds
// downsampleVariance), the pass's taps read it bilinearly (adds
// bilinearReconstructionVariance of the level), and the final pass reads stage k bilinearly
// from its level (adds it once more; stage 0 is computed per pixel and never read back). Each
// pass's increment is the fitted one less what those add, so each stage as the final pass
// reads it keeps the fit's cumulative variance; an increment that would go below 5% of the
// fitted one is held there (the residual then shows it). Empty or all-zero spacings give
// fitBlurKernels(passes, disc_taps, radius_scale) exactly; otherwise passes + 1 entries.
std::vector<BlurPassKernel> fitBlurKernels(int passes, int disc_taps, float radius_scale,
                                           const std::vector<double>& stage_spacing_mm);

// How well K passes, combined with their stage weights, approximate the profile: the largest
// error of the encircled energy, max over r of |E_fit(r) - E_profile(r)|, per channel, as a
// share of all scattered light (0: exact). With no blur the fit is a delta and misplaces all
// the light the profile scatters beyond its own delta: 0.767, 0.545, 0.351 for r, g, b. Uses
// the kernels' discrete variances and weights, so a mis-set weight shows.
glm::dvec3 profileFitResidual(const std::vector<BlurPassKernel>& kernels);
// The same for stages at levels (`stage_spacing_mm` as fitBlurKernels takes it): stage k's
// variance as the final pass reads it is then the kernels' up to k plus what the
// downsampling, the taps' and the read-back's bilinear reconstruction add. Empty spacings:
// the overload above.
glm::dvec3 profileFitResidual(const std::vector<BlurPassKernel>& kernels,
                              const std::vector<double>& stage_spacing_mm);

// The blur across a straight edge that runs along the light map's v axis, computed on the CPU
// as shaders_es/poisson_blur.frag computes it: `stage0` holds the unblurred light at the texel
// centres of one row (u), `mm_per_texel` apart; the light map is constant along v, so each
// pass's bilinear lookups at taps[i] * radius_mm reduce to linear interpolation along u at
// taps[i].x * radius_mm, clamped at the row's ends. Per-channel tap weights are normalised;
// the result is the stage sum (source_weight * stage 0 + sum of stage_weight * stage k) per
// channel at the same texel centres: what the combined light map holds across a shadow edge.
std::vector<glm::dvec3> blurLightMapRow(const std::vector<BlurPassKernel>& kernels,
                                        const std::vector<double>& stage0, double mm_per_texel);

// What the GPU does with stages at levels, on one row (full coverage, constant along v): pass
// k runs at level `pass_levels[k]` (0 = the row's own texels, level L = texels 2^L times
// wider, the row's length divisible by 2^L). Its source, stage k - 1 (stage 0 at level 0),
// is first downsampled 2x per level (DownsamplePass: pairwise means) to the pass's level if
// it is finer; the pass then blurs as blurLightMapRow does at mm_per_texel * 2^L (taps read
// with linear interpolation, clamped at the row's ends); each stage is read back at the
// row's texel centres by linear interpolation from its level (the final pass's bilinear
// lookup, clamped to the level's texel centres). Returns the stages themselves, stage 0
// first: stages[k][i] is stage k per channel at texel i (weights are not applied).
std::vector<std::vector<glm::dvec3>> blurLightMapRowStages(
    const std::vector<BlurPassKernel>& kernels, const std::vector<double>& stage0,
    double mm_per_texel, const std::vector<int>& pass_levels);
// The stage sum of those stages with the kernels' weights (source_weight on stage 0).
std::vector<glm::dvec3> sumStages(const std::vector<BlurPassKernel>& kernels,
                                  const std::vector<std::vector<glm::dvec3>>& stages);

// Per-axis variance (mm^2) of a discrete, normalised filter with these taps and weights.
glm::dvec3 discreteVariance(const std::vector<glm::vec2>& taps,
                            const std::vector<glm::vec3>& weights, float radius_mm);

}  // namespace skin
