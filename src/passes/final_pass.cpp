#include "passes/final_pass.hpp"

#include "base/tone_map.hpp"
#include "passes/pass_support.hpp"

namespace skin {

FinalPass::FinalPass() : program_("final.vert", "final.frag", {maxLightsDefine()}) {}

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
  if (inputs.light_map) inputs.light_map->bind(unit::kLightMap);
  program_.set("u_preintegrated_lut", unit::kPreintegratedLut);
  program_.set("u_lut_curvature_range", inputs.lut_curvature_range_per_mm);
  if (inputs.preintegrated_lut) inputs.preintegrated_lut->bind(unit::kPreintegratedLut);
  preintegrated_ = inputs.preintegrated_lut != nullptr;
  program_.set("u_albedo", unit::kAlbedo);
  program_.set("u_specular_map", unit::kSpecularMap);
  program_.set("u_alpha_blend", 0);
  for (const MeshDraw& d : objects) {
    if (d.use_light_map && !inputs.light_map) {
      throw GlError("final pass: a skin draw needs a light map and none was given");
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

void FinalPass::draw(const MeshDraw& d) const {
  setMeshUniforms(program_, d);
  program_.set("u_object_to_clip", d.object_to_clip);
  program_.set("u_use_light_map", d.use_light_map ? 1 : 0);
  program_.set("u_preintegrated", preintegrated_ && d.role == MeshRole::kSkin ? 1 : 0);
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
