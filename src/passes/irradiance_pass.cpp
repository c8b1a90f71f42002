#include "passes/irradiance_pass.hpp"

#include "passes/pass_support.hpp"

namespace skin {

IrradiancePass::IrradiancePass(bool half_float_target)
    : program_("texture_space.vert", "irradiance.frag",
               lightMapStoreDefines(half_float_target, {maxLightsDefine()})) {}

void IrradiancePass::run(const RenderTarget& light_map, const std::vector<MeshDraw>& skin,
                         const Lighting& lighting, float encode_scale, bool cull_mask) const {
  beginTextureSpaceRaster(light_map, cull_mask);
  draw(skin, lighting, encode_scale, cull_mask);
}

void IrradiancePass::run(const RenderTarget& light_map, int size, const std::vector<MeshDraw>& skin,
                         const Lighting& lighting, float encode_scale, bool cull_mask) const {
  light_map.bindForDrawing(size, size);
  // UV charts may be wound either way, and every covered texel must be shaded exactly once.
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  // glClear ignores the viewport: the scissor keeps it to the used square (what lies outside
  // belongs to no pass of this frame, and clearing it would only cost bandwidth).
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, size, size);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  useCullMask(cull_mask);
  draw(skin, lighting, encode_scale, cull_mask);
}

void IrradiancePass::draw(const std::vector<MeshDraw>& skin, const Lighting& lighting,
                          float encode_scale, bool cull_mask) const {
  program_.use();
  setLightingUniforms(program_, lighting);
  program_.set("u_encode_scale", encode_scale);
  for (const MeshDraw& draw : skin) {
    setMeshUniforms(program_, draw);
    draw.mesh->draw(cull_mask ? draw.facing_triangles : nullptr);
  }
  useCullMask(false);
  checkGl("irradiance pass");
}

}  // namespace skin
