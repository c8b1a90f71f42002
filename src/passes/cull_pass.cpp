#include "passes/cull_pass.hpp"

namespace skin {

CullPass::CullPass()
    : program_("texture_space.vert", "cull.frag"),
      ring_program_("cull_ring.vert", "cull_ring.frag") {}

void CullPass::setDilationRing(const std::vector<RingSpan>& spans, int size) {
  std::vector<glm::vec2> triangles;
  triangles.reserve(spans.size() * 6);
  const float to_clip = 2.0f / static_cast<float>(size);
  for (const RingSpan& s : spans) {
    // Edges on texel boundaries: the quad covers exactly the centres x0..x1 of row y.
    const float left = s.x0 * to_clip - 1.0f, right = (s.x1 + 1) * to_clip - 1.0f;
    const float bottom = s.y * to_clip - 1.0f, top = (s.y + 1) * to_clip - 1.0f;
    triangles.insert(
        triangles.end(),
        {{left, bottom}, {right, bottom}, {right, top}, {left, bottom}, {right, top}, {left, top}});
  }
  Ring& ring = rings_[size];
  ring.vertex_count = static_cast<GLsizei>(triangles.size());
  if (triangles.empty()) return;
  if (!ring.vertex_array) {
    ring.vertex_array = genVertexArray();
    ring.vertices = genBuffer();
  }
  glBindVertexArray(ring.vertex_array.get());
  glBindBuffer(GL_ARRAY_BUFFER, ring.vertices.get());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(triangles.size() * sizeof(glm::vec2)),
               triangles.data(), GL_STATIC_DRAW);
  const GLint location = glGetAttribLocation(ring_program_.name(), "a_position");
  if (location < 0) throw GlError("cull_ring.vert: no attribute a_position");
  glEnableVertexAttribArray(static_cast<GLuint>(location));
  glVertexAttribPointer(static_cast<GLuint>(location), 2, GL_FLOAT, GL_FALSE, sizeof(glm::vec2),
                        nullptr);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  checkGl("cull pass: dilation ring (" + std::to_string(spans.size()) + " spans)");
}

bool CullPass::hasDilationRing(int size) const {
  const auto it = rings_.find(size);
  return it != rings_.end() && it->second.vertex_count > 0;
}

void CullPass::run(const RenderTarget& target, const std::vector<MeshDraw>& skin, bool with_ring,
                   const glm::vec3& camera_position_head, float margin) const {
  run(target, target.width(), skin, with_ring, camera_position_head, margin);
}

void CullPass::run(const RenderTarget& target, int size, const std::vector<MeshDraw>& skin,
                   bool with_ring, const glm::vec3& camera_position_head, float margin) const {
  target.bindForDrawing(size, size);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_ALWAYS);
  glDepthMask(GL_TRUE);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);  // depth only: the mask
  glClearDepthf(1.0f);
  // glClear ignores the viewport: the scissor keeps it to the square this size uses.
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, size, size);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const auto ring = rings_.find(size);
  if (with_ring && ring != rings_.end() && ring->second.vertex_count > 0) {
    ring_program_.use();
    glBindVertexArray(ring->second.vertex_array.get());
    glDrawArrays(GL_TRIANGLES, 0, ring->second.vertex_count);
    glBindVertexArray(0);
  }
  program_.use();
  program_.set("u_camera_position_head", camera_position_head);
  program_.set("u_cull_margin", margin);
  for (const MeshDraw& draw : skin) {
    program_.set("u_object_to_head", draw.object_to_head);
    program_.set("u_normal_matrix", draw.normal_matrix);
    draw.mesh->draw(draw.facing_triangles);
  }
  // Thin skin: every texel, facing or not (a cosine is never below -2).
  program_.set("u_cull_margin", 2.0f);
  for (const MeshDraw& draw : skin) {
    if (!draw.never_culled_triangles || draw.never_culled_triangles->indexCount() == 0) continue;
    program_.set("u_object_to_head", draw.object_to_head);
    program_.set("u_normal_matrix", draw.normal_matrix);
    draw.mesh->draw(draw.never_culled_triangles);
  }
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  checkGl("cull pass");
}

}  // namespace skin
