#include "passes/copy_pass.hpp"

namespace skin {

CopyPass::CopyPass(bool half_float_target)
    : program_("fullscreen.vert", "copy_tap.frag", lightMapStoreDefines(half_float_target)),
      empty_vertex_array_(genVertexArray()) {}

void CopyPass::run(const RenderTarget& source, const RenderTarget& target) const {
  if (source.width() != target.width() || source.height() != target.height()) {
    throw GlError("copy pass: source " + std::to_string(source.width()) + "x" +
                  std::to_string(source.height()) + " and target " +
                  std::to_string(target.width()) + "x" + std::to_string(target.height()) +
                  " differ in size");
  }
  target.bindForDrawing();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  program_.use();
  source.texture().bind(unit::kSource);
  program_.set("u_source", unit::kSource);
  program_.set("u_texel_size", glm::vec2(1.0f / source.width(), 1.0f / source.height()));
  glBindVertexArray(empty_vertex_array_.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  checkGl("copy pass");
}

}  // namespace skin
