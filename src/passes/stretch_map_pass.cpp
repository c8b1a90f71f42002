#include "passes/stretch_map_pass.hpp"

#include "passes/pass_support.hpp"

namespace skin {

StretchMapPass::StretchMapPass() : program_("texture_space.vert", "stretch_map.frag") {}

void StretchMapPass::run(const RenderTarget& stretch_map, const std::vector<MeshDraw>& skin) const {
  beginTextureSpaceRaster(stretch_map, false);
  program_.use();
  program_.set("u_mm_per_unit", 1000.0f);
  for (const MeshDraw& draw : skin) {
    program_.set("u_object_to_head", draw.object_to_head);
    program_.set("u_normal_matrix", draw.normal_matrix);
    draw.mesh->draw();
  }
  checkGl("stretch map pass");
}

}  // namespace skin
