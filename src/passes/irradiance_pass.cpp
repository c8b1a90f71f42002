#include "passes/irradiance_pass.hpp"

#include "passes/pass_support.hpp"

namespace skin {

IrradiancePass::IrradiancePass(bool half_float_target)
    : program_("texture_space.vert", "irradiance.frag",
               half_float_target ? std::vector<std::string>{"LIGHT_MAP_HALF_FLOAT 1"}
                                 : std::vector<std::string>{}) {}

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
