#include "passes/stretch_map_pass.hpp"

#include "passes/pass_support.hpp"

namespace skin {

StretchMapPass::StretchMapPass() : program_("texture_space.vert", "stretch_map.frag") {}

void StretchMapPass::run(const RenderTarget& stretch_map, const std::vector<MeshDraw>& skin) const {
  run(stretch_map, stretch_map.width(), skin);
}

void StretchMapPass::run(const RenderTarget& stretch_map, int size,
                         const std::vector<MeshDraw>& skin) const {
  stretch_map.bindForDrawing(size, size);
  // UV charts may be wound either way, and every covered texel must be written once.
  glDisable(GL_CULL_FACE);
  useCullMask(false);
  glDisable(GL_BLEND);
  // a = 0 marks gutters; glClear ignores the viewport, so the scissor keeps it to the square.
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, size, size);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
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
