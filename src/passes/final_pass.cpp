#include "passes/final_pass.hpp"

#include <cmath>

namespace skin {
namespace {

std::vector<std::string> techniqueDefines(Technique technique) {
  if (technique == Technique::kPlain) return {"TECHNIQUE_PLAIN 1"};
  return {};
}

float srgbEncode(float c) {
  c = std::fmax(0.0f, std::fmin(1.0f, c));
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

}  // namespace

FinalPass::FinalPass(Technique technique)
    : technique_(technique), program_("final.vert", "final.frag", techniqueDefines(technique)) {}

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
  glClearColor(srgbEncode(inputs.background.r), srgbEncode(inputs.background.g),
               srgbEncode(inputs.background.b), 1.0f);
  glClearDepthf(1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  program_.use();
  setLightingUniforms(program_, lighting);
  program_.set("u_camera_position_head", inputs.camera_position_head);
  program_.set("u_exposure", inputs.exposure);
  program_.set("u_light_map", unit::kLightMap);
  program_.set("u_light_map_decode", inputs.light_map_decode);
  if (technique_ == Technique::kTextureSpace) {
    if (!inputs.light_map) throw GlError("final pass: texture-space technique without a light map");
    inputs.light_map->bind(unit::kLightMap);
  }
  program_.set("u_albedo", unit::kAlbedo);
  program_.set("u_specular_map", unit::kSpecularMap);
  for (const MeshDraw& draw : objects) {
    setMeshUniforms(program_, draw);
    program_.set("u_object_to_clip", draw.object_to_clip);
    const MaterialTextures& m = draw.material;
    program_.set("u_base_color", m.base_color);
    program_.set("u_has_albedo", m.albedo ? 1 : 0);
    if (m.albedo) m.albedo->bind(unit::kAlbedo);
    program_.set("u_has_specular_map", m.specular_map ? 1 : 0);
    if (m.specular_map) m.specular_map->bind(unit::kSpecularMap);
    program_.set("u_roughness", m.roughness);
    program_.set("u_specular_intensity", m.specular_intensity);
    draw.mesh->draw();
  }
  glDisable(GL_CULL_FACE);
  checkGl("final pass");
}

}  // namespace skin
