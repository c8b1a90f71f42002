#include "passes/cull_pass.hpp"

namespace skin {

CullPass::CullPass()
    : program_("texture_space.vert", "cull.frag"),
      gutter_program_("fullscreen.vert", "cull_gutter.frag"),
      empty_vertex_array_(genVertexArray()) {}

void CullPass::run(const RenderTarget& target, const std::vector<MeshDraw>& skin,
                   const Texture2D* stretch_map, const glm::vec3& camera_position_head,
                   float margin) const {
  target.bindForDrawing();
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_ALWAYS);
  glDepthMask(GL_TRUE);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);  // depth only: the mask
  glClearDepthf(1.0f);
  glClear(GL_DEPTH_BUFFER_BIT);
  if (stretch_map) {
    gutter_program_.use();
    stretch_map->bind(unit::kStretch);
    gutter_program_.set("u_stretch", unit::kStretch);
    glBindVertexArray(empty_vertex_array_.get());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  }
  program_.use();
  program_.set("u_camera_position_head", camera_position_head);
  program_.set("u_cull_margin", margin);
  for (const MeshDraw& draw : skin) {
    program_.set("u_object_to_head", draw.object_to_head);
    program_.set("u_normal_matrix", draw.normal_matrix);
    draw.mesh->draw();
  }
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  checkGl("cull pass");
}

void useCullMask(bool enabled) {
  if (enabled) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_EQUAL);
    glDepthMask(GL_FALSE);
  } else {
    glDisable(GL_DEPTH_TEST);
  }
}

}  // namespace skin
