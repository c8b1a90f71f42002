#include "passes/irradiance_pass.hpp"

namespace skin {

IrradiancePass::IrradiancePass() : program_("texture_space.vert", "irradiance.frag") {}

void beginTextureSpaceRaster(const RenderTarget& target) {
  target.bindForDrawing();
  // UV charts may be wound either way, and every covered texel must be shaded exactly once.
  glDisable(GL_CULL_FACE);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

void IrradiancePass::run(const RenderTarget& light_map, const std::vector<MeshDraw>& skin,
                         const Lighting& lighting, float encode_scale) const {
  beginTextureSpaceRaster(light_map);
  program_.use();
  setLightingUniforms(program_, lighting);
  program_.set("u_encode_scale", encode_scale);
  for (const MeshDraw& draw : skin) {
    setMeshUniforms(program_, draw);
    draw.mesh->draw();
  }
  checkGl("irradiance pass");
}

}  // namespace skin
