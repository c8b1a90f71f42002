#include "passes/final_pass.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/tone_map.hpp"
#include "passes/pass_support.hpp"

namespace skin {

namespace {

// The texture stages' units: after unit::'s, up to 15 (GLES 3.0 guarantees 16 fragment units,
// which is what the boards' GPUs have), then two units of samplers only the texture-space
// passes have (they bind their own textures every run), so 6 stages fit in 16 units.
constexpr int kTextureStageUnits[kMaxTextureStages] = {
    12, 13, 14, 15, unit::kKernelSize, unit::kStretch};
constexpr int kFragmentUnitsNeeded = 16;

std::vector<std::string> finalDefines() {
  return {maxLightsDefine(), "MAX_TEXTURE_STAGES " + std::to_string(kMaxTextureStages),
          "FOLDED_SHADOW_TAPS " + std::to_string(kFoldedShadowTaps)};
}

void requireFragmentUnits() {
  GLint units = 0;
  glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &units);
  if (units < kFragmentUnitsNeeded) {
    throw GlError("final pass: needs " + std::to_string(kFragmentUnitsNeeded) +
                  " fragment texture units, GL_MAX_TEXTURE_IMAGE_UNITS is " +
                  std::to_string(units));
  }
}

bool anyPositive(const glm::vec3& v) {
  return v.x > 0.0f || v.y > 0.0f || v.z > 0.0f;
}

}  // namespace

std::array<glm::vec2, kFoldedShadowTaps> foldedShadowTapOffsets() {
  constexpr int kRings = kFoldedShadowTaps / 4;
  constexpr double kPi = 3.14159265358979323846;
  const double ring_turn_rad[kRings] = {0.0, 52.5 * kPi / 180.0, 15.0 * kPi / 180.0};
  double radius[kRings];
  double mean_square = 0.0;
  for (int ring = 0; ring < kRings; ++ring) {
    // Rayleigh quantile: the radius inside which a 2D unit Gaussian holds (ring + 1/2)/kRings.
    radius[ring] = std::sqrt(-2.0 * std::log(1.0 - (ring + 0.5) / kRings));
    mean_square += radius[ring] * radius[ring] / kRings;
  }
  // Scale to mean r^2 = 2: each axis then has variance exactly 1.
  const double scale = std::sqrt(2.0 / mean_square);
  std::array<glm::vec2, kFoldedShadowTaps> offsets;
  for (int ring = 0; ring < kRings; ++ring) {
    for (int quarter = 0; quarter < 4; ++quarter) {
      const double angle = ring_turn_rad[ring] + quarter * kPi / 2.0;
      offsets[ring * 4 + quarter] =
          glm::vec2(static_cast<float>(scale * radius[ring] * std::cos(angle)),
                    static_cast<float>(scale * radius[ring] * std::sin(angle)));
    }
  }
  return offsets;
}

std::vector<std::string> FinalPass::programDefines() {
  return finalDefines();
}

FinalPass::FinalPass() : program_("final.vert", "final.frag", finalDefines()) {
  requireFragmentUnits();
}

void FinalPass::run(const RenderTarget& target, const std::vector<MeshDraw>& objects,
                    const Lighting& lighting, const FinalInputs& inputs) const {
  target.bindForDrawing();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  // The background is written sRGB-encoded, like everything the final pass writes.
  if (inputs.linear_output) {
    glClearColor(inputs.background.r, inputs.background.g, inputs.background.b, 1.0f);
  } else {
    glClearColor(srgbEncode(inputs.background.r), srgbEncode(inputs.background.g),
                 srgbEncode(inputs.background.b), 1.0f);
  }
  glClearDepthf(1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  program_.use();
  setLightingUniforms(program_, lighting);
  program_.set("u_camera_position_head", inputs.camera_position_head);
  program_.set("u_exposure", inputs.exposure);
  program_.set("u_diffuse_only", inputs.diffuse_only ? 1 : 0);
  program_.set("u_linear_output", inputs.linear_output ? 1 : 0);
  program_.set("u_light_map", unit::kLightMap);
  program_.set("u_light_map_decode", inputs.light_map_decode);
  program_.set("u_light_map_uv_scale", inputs.light_map_uv_scale);
  if (inputs.light_map) inputs.light_map->bind(unit::kLightMap);
  setPerPixelUniforms(lighting, inputs);
  program_.set("u_preintegrated_lut", unit::kPreintegratedLut);
  program_.set("u_lut_curvature_range", inputs.lut_curvature_range_per_mm);
  if (inputs.preintegrated_lut) inputs.preintegrated_lut->bind(unit::kPreintegratedLut);
  preintegrated_ = inputs.preintegrated_lut != nullptr;
  program_.set("u_albedo", unit::kAlbedo);
  program_.set("u_specular_map", unit::kSpecularMap);
  program_.set("u_alpha_blend", 0);
  for (const MeshDraw& d : objects) {
    if (d.use_light_map && !inputs.light_map && !inputs.per_pixel) {
      throw GlError("final pass: a skin draw needs a light map or per-pixel stages, none given");
    }
    if (d.role != MeshRole::kHair) draw(d);
  }
  // Hair over the rest, both faces, blended; it must not hide what is behind it from depth.
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  // The image stays opaque: blend colour only, keep the destination's alpha.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glDepthMask(GL_FALSE);
  program_.set("u_alpha_blend", 1);
  for (const MeshDraw& d : objects) {
    if (d.role == MeshRole::kHair) draw(d);
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  checkGl("final pass");
}

void FinalPass::setPerPixelUniforms(const Lighting& lighting, const FinalInputs& inputs) const {
  program_.set("u_specular_shadow_per_pixel", inputs.specular_shadow_per_pixel ? 1 : 0);
  for (int i = 0; i < kMaxTextureStages; ++i) {
    const std::string name = "u_texture_stage[" + std::to_string(i) + "]";
    program_.set(name.c_str(), kTextureStageUnits[i]);
  }
  program_.set("u_per_pixel", inputs.per_pixel ? 1 : 0);
  if (!inputs.per_pixel) {
    program_.set("u_texture_stage_count", 0);
    program_.set("u_folded_filter", 0);
    return;
  }
  const PerPixelDiffuse& per_pixel = *inputs.per_pixel;
  const auto& stages = per_pixel.texture_stages;
  if (stages.size() > static_cast<std::size_t>(kMaxTextureStages)) {
    throw GlError(
        "final pass: " + std::to_string(stages.size()) +
        " texture stages, at most kMaxTextureStages = " + std::to_string(kMaxTextureStages));
  }
  std::vector<glm::vec2> uv_scales(kMaxTextureStages, glm::vec2(1.0f));
  std::vector<glm::vec3> weights(kMaxTextureStages, glm::vec3(0.0f));
  for (std::size_t i = 0; i < stages.size(); ++i) {
    if (!stages[i].texture) {
      throw GlError("final pass: texture stage " + std::to_string(i) + " has no texture");
    }
    stages[i].texture->bind(kTextureStageUnits[i]);
    uv_scales[i] = stages[i].uv_scale;
    weights[i] = stages[i].weight;
  }
  program_.set("u_texture_stage_count", static_cast<int>(stages.size()));
  program_.setArray("u_texture_stage_uv_scale", uv_scales);
  program_.setArray("u_texture_stage_weight", weights);
  program_.set("u_sharp_weight", per_pixel.sharp_weight);
  program_.set("u_folded_weight", per_pixel.folded_weight);
  // The folded term's wider shadow only where it is weighed in and differs from the sharp one.
  const bool folded_filter = lighting.shadow_map && anyPositive(per_pixel.folded_weight) &&
                             per_pixel.folded_shadow_sigma_texels > 0.0f;
  program_.set("u_folded_filter", folded_filter ? 1 : 0);
  if (folded_filter) {
    const float texel_uv_per_sigma =
        per_pixel.folded_shadow_sigma_texels / static_cast<float>(lighting.shadow_map->size());
    std::vector<glm::vec2> offsets_uv;
    for (const glm::vec2& offset : foldedShadowTapOffsets()) {
      offsets_uv.push_back(offset * texel_uv_per_sigma);
    }
    program_.setArray("u_folded_tap_offsets", offsets_uv);
  }
}

void FinalPass::draw(const MeshDraw& d) const {
  setMeshUniforms(program_, d);
  program_.set("u_object_to_clip", d.object_to_clip);
  program_.set("u_use_light_map", d.use_light_map ? 1 : 0);
  // Skin drawn without a light map: all skin under technique preintegrated, and under
  // texture_space the skin that has no unwrap.
  program_.set("u_preintegrated",
               preintegrated_ && d.role == MeshRole::kSkin && !d.use_light_map ? 1 : 0);
  const MaterialTextures& m = d.material;
  program_.set("u_base_color", m.base_color);
  program_.set("u_has_albedo", m.albedo ? 1 : 0);
  if (m.albedo) m.albedo->bind(unit::kAlbedo);
  program_.set("u_has_specular_map", m.specular_map ? 1 : 0);
  if (m.specular_map) m.specular_map->bind(unit::kSpecularMap);
  program_.set("u_roughness", m.roughness);
  program_.set("u_specular_intensity", m.specular_intensity);
  program_.set("u_alpha_cutoff", m.alpha_cutoff);
  d.mesh->draw();
}

}  // namespace skin
