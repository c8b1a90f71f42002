// Paper step 4: the mesh from the camera with the blurred light map as diffuse irradiance and
// a specular lobe per light (or, for the plain technique, direct Lambert).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

// The most texture-space stages the final pass reads (MAX_TEXTURE_STAGES in final.frag, defined
// from this constant by the pass).
inline constexpr int kMaxTextureStages = 6;

// The folded term's shadow filter (FOLDED_SHADOW_TAPS in final.frag): this many hardware 2x2
// PCF lookups of equal weight around the point.
inline constexpr int kFoldedShadowTaps = 12;
// Their offsets for sigma = 1 shadow texel (the pass scales them by folded_shadow_sigma_texels):
// three rings of four taps 90 degrees apart, so the mean is 0 and the second moment along
// every direction is exactly 1 (a ring of four at radius r adds r^2/2 in every direction), at
// radii that are the Rayleigh distribution's quantiles (k + 1/2)/3 scaled to mean r^2 = 2. The
// filtered shadow's variance is then sigma^2 + the PCF's own (1/12 texel^2 across an edge on a
// texel boundary: bilinear comparison is a 1-texel ramp). The rings are turned 0, 52.5 and 15
// degrees: the staircase a straight edge then shows stays within 0.03 / 0.05 / 0.075 of the
// step through that Gaussian at sigma = 1 / 2 / 4 texels when the edge runs along a texel axis
// or diagonal, and within 0.03 / 0.06 / 0.10 / 0.12 at sigma = 0.5 / 1 / 2 / 4 in the worst
// direction (no turn of the rings does better than 0.09 at sigma = 2: twelve taps' limit).
std::array<glm::vec2, kFoldedShadowTaps> foldedShadowTapOffsets();

// One blurred stage of d'Eon's sum as the final pass reads it: from its own level (a texture
// allocated at the preset's largest size for that level, used over a viewport of it).
struct TextureStage {
  const Texture2D* texture = nullptr;  // rgb = irradiance * encode scale, a = coverage
  glm::vec2 uv_scale{1.0f};            // light-map uv -> this texture's coordinates
  glm::vec3 weight{0.0f};              // per channel
};

// The diffuse light of a skin draw (use_light_map) when stage 0 is computed per pixel:
//   sharp_weight  * E(x, the shadow map's own PCF)
// + folded_weight * E(x, the shadow filtered by a Gaussian of folded_shadow_sigma_texels)
// + sum over texture_stages of weight * stage(x)
// where E is the irradiance the irradiance pass would store (the lights through the shadow
// map, plus the ambient). Per channel, the three weights together sum to 1.
struct PerPixelDiffuse {
  glm::vec3 sharp_weight{0.0f};   // stage 0
  glm::vec3 folded_weight{0.0f};  // the stages folded into the per-pixel term this frame
  // Standard deviation of the folded term's shadow filter, in shadow-map texels (the folded
  // stages' weighted variance, times the kernel-size multiplier squared, in mm^2, over mm per
  // shadow texel squared). 0: no widening.
  float folded_shadow_sigma_texels = 0.0f;
  std::vector<TextureStage> texture_stages;  // at most kMaxTextureStages
};

struct FinalInputs {
  // For the draws with use_light_map when per_pixel is empty: the whole stage sum (stage 0
  // included), as the fixed-resolution pipeline and a reused far-LOD light map hold it.
  const Texture2D* light_map = nullptr;
  float light_map_decode = 1.0f;       // also decodes texture_stages
  glm::vec2 light_map_uv_scale{1.0f};  // light-map uv -> light_map's coordinates
  // Set: stage 0 (and the folded stages) per pixel, the rest from texture_stages.
  std::optional<PerPixelDiffuse> per_pixel;
  // The shadowed key light's specular: true, the per-pixel shadow (a shadow map was rendered
  // this frame); false, the blurred light map's luminance over the key's unshadowed
  // irradiance (the paper's way, and the only one when the light map is reused).
  bool specular_shadow_per_pixel = false;
  glm::vec3 camera_position_head{0.0f};
  glm::vec3 background{0.02f, 0.02f, 0.025f};  // linear
  float exposure = 1.0f;
  // Pre-integrated skin: skin draws without use_light_map (technique preintegrated, or skin
  // without an unwrap under texture_space) look their diffuse up here by (N.L, curvature in
  // 1/mm over [min, max]). Null: they get direct Lambert (technique plain).
  const Texture2D* preintegrated_lut = nullptr;
  glm::vec2 lut_curvature_range_per_mm{0.0f, 1.0f};
  bool diffuse_only = false;  // no specular (measurement: the diffuse model alone)
  // The linear colour, neither tone mapped nor sRGB-encoded, for a float target (measurement);
  // the background is then cleared to its linear value too.
  bool linear_output = false;
};

class FinalPass {
 public:
  // The defines final.frag cannot compile without: MAX_LIGHTS, MAX_TEXTURE_STAGES and
  // FOLDED_SHADOW_TAPS, from the C++ constants, so shader and code cannot drift.
  static std::vector<std::string> programDefines();
  FinalPass();
  // Clears `target` (colour + depth) and draws every object: opaque ones first, then hair,
  // alpha-blended without depth writes.
  void run(const RenderTarget& target, const std::vector<MeshDraw>& objects,
           const Lighting& lighting, const FinalInputs& inputs) const;

 private:
  void setPerPixelUniforms(const Lighting& lighting, const FinalInputs& inputs) const;
  void draw(const MeshDraw& draw) const;
  Program program_;
  mutable bool preintegrated_ = false;  // set per run()
};

}  // namespace skin
