#include "passes/irradiance_pass.hpp"

#include "passes/pass_support.hpp"

namespace skin {

IrradiancePass::IrradiancePass(bool half_float_target)
    : program_("texture_space.vert", "irradiance.frag",
               lightMapStoreDefines(half_float_target, {maxLightsDefine()})) {}

void IrradiancePass::run(const RenderTarget& light_map, const std::vector<MeshDraw>& skin,
                         const Lighting& lighting, float encode_scale, bool cull_mask) const {
  beginTextureSpaceRaster(light_map, cull_mask);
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
