#include "passes/texture_view_pass.hpp"

namespace skin {

TextureViewPass::TextureViewPass()
    : program_("fullscreen.vert", "texture_view.frag"), empty_vertex_array_(genVertexArray()) {}

void TextureViewPass::run(const Texture2D& source, const RenderTarget& target, bool single_channel,
                          bool is_depth_compare_texture) const {
  target.bindForDrawing();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  program_.use();
  source.bind(unit::kSource);
  if (is_depth_compare_texture) {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_NONE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  program_.set("u_texture", unit::kSource);
  program_.set("u_single_channel", single_channel ? 1 : 0);
  program_.set("u_target_size", glm::vec2(target.width(), target.height()));
  glBindVertexArray(empty_vertex_array_.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  if (is_depth_compare_texture) {
    source.bind(unit::kSource);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  }
  checkGl("texture view pass");
}

}  // namespace skin
