#include "passes/hair_shadow_pass.hpp"

namespace skin {

HairShadowPass::HairShadowPass() : program_("hair_shadow.vert", "hair_shadow.frag") {}

void HairShadowPass::run(const DepthTarget& target, const std::vector<MeshDraw>& hair) const {
  if (!target.hasHairOpacity())
    throw GlError("hair shadow pass: the shadow target has no hair opacity");
  target.bindForDrawing();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);  // hair behind the nearest opaque caster shadows nothing it can see
  glDepthMask(GL_FALSE);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE);  // layers of hair add their opacity
  program_.use();
  program_.set("u_albedo", unit::kAlbedo);
  for (const MeshDraw& draw : hair) {
    program_.set("u_object_to_light_clip", draw.object_to_light_clip);
    program_.set("u_base_color", draw.material.base_color);
    program_.set("u_has_albedo", draw.material.albedo ? 1 : 0);
    if (draw.material.albedo) draw.material.albedo->bind(unit::kAlbedo);
    draw.mesh->draw();
  }
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  checkGl("hair shadow pass");
}

}  // namespace skin
