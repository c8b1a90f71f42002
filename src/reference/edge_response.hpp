// The closed-form answer at a straight shadow edge, and the fit that compares a measured edge
// with it (issue 13, item 4).
//
// Light E = 0 for x < 0 and 1 for x > 0 on an infinite flat slab of skin, scattered by the
// six-Gaussian profile (scene/skin_profile.hpp): each 2-D Gaussian integrates over the lit
// half-plane to Φ(x / σ_i), so the scattered irradiance across the edge is, per channel,
//
//   E(x) = Σ_i w_i Φ(x / σ_i),        σ_i² = v_i, the published variances,
//
// the mirror image of skinProfileStepResponse (E(x) = skinProfileStepResponse(−x)). A renderer
// does not see a perfectly hard edge, so the model can be convolved with the filter its
// measurement adds (EdgeFilter):
// - a box of width b: the shadow map's bilinear PCF turns a hard edge into a linear ramp one
//   projected shadow texel wide, and a ramp is the step convolved with a box;
// - a Gaussian of variance s: e.g. the light map's bilinear reconstruction (texel² / 6 per
//   axis). Variances add under convolution, so each σ_i² becomes v_i + s.
// The box is applied in closed form: with Ψ(z) = ∫_{-∞}^{z} Φ = z Φ(z) + φ(z),
//   (Φ(·/σ) ⊛ box_b)(x) = (σ / b) [Ψ((x + b/2) / σ) − Ψ((x − b/2) / σ)].
//
// Distances in millimetres along the slab, across the edge, positive on the lit side.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace skin {

// What the measurement adds to the physical edge, both zero for an exact one.
struct EdgeFilter {
  double box_width_mm = 0.0;  // a centred box (PCF's ramp), full width
  double variance_mm2 = 0.0;  // an extra Gaussian, variance per axis
};

// E ⊛ box ⊛ Gaussian at x, per channel (R, G, B), normalised: 0 far on the dark side, 1 far on
// the lit side, exactly ½ at x = 0 (the model is odd about the edge).
glm::dvec3 edgeResponse(double x_mm, const EdgeFilter& filter = {});

// Where the filtered model crosses `level` (in (0, 1)), per channel, by bisection to 1e-9 mm.
glm::dvec3 edgeResponseCrossingMm(double level, const EdgeFilter& filter = {});

// The filtered model's 10–90% width per channel: x where it reaches 0.9 minus x where it
// reaches 0.1.
glm::dvec3 edgeWidth1090Mm(const EdgeFilter& filter = {});

// Half-width of the band about the edge that max_deviation leaves out: inside it the narrowest
// Gaussian (σ = 0.08 mm), which the CPU reference treats as a delta, dominates the shape.
constexpr double kEdgeCoreHalfWidthMm = 0.25;

struct EdgeFit {
  double edge_mm = 0.0;  // the fitted edge position x₀, one for all three channels
  glm::dvec3 dark{0.0};  // fitted level far on the dark side (x → −∞), in the data's units
  glm::dvec3 lit{0.0};   // fitted level far on the lit side (x → +∞)
  glm::dvec3 width_mm{0.0};        // the data's 10–90% width (NaN where a crossing is missing)
  glm::dvec3 model_width_mm{0.0};  // the filtered model's, edgeWidth1090Mm(filter)
  // Largest |(value − dark) / (lit − dark) − model(x − x₀)| over samples with
  // |x − x₀| > kEdgeCoreHalfWidthMm, in % of the step; and the x − x₀ where it occurs.
  glm::dvec3 max_deviation_percent{0.0};
  glm::dvec3 max_deviation_at_mm{0.0};
  std::size_t samples_outside_core = 0;
};

// Fits the filtered model to samples of irradiance across an edge, lit side towards +x:
// `value[k]` is measured at `x_mm[k]` (any order, any units, one scale per channel). For a
// trial x₀ the levels are the linear least-squares fit value ≈ dark + (lit − dark) ·
// model(x − x₀) per channel; x₀ minimises the sum over channels of each channel's squared
// residual divided by its squared step (so a dim channel counts as much as a bright one): a
// scan over the samples' range, then golden-section search to 1e-6 mm. All samples take part
// in the fit, the core too (the model and a delta-treated core differ symmetrically about x₀,
// so the core does not pull x₀). Measured widths come from the normalised data by linear
// interpolation between the samples where it first crosses 0.1 going from x₀ towards −x and
// 0.9 going towards +x.
// Throws std::invalid_argument when the sizes differ, there are fewer than 4 samples, or a
// position or value is not finite.
EdgeFit fitEdge(const std::vector<double>& x_mm, const std::vector<glm::dvec3>& value,
                const EdgeFilter& filter = {});

}  // namespace skin
