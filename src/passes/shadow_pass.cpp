#include "passes/shadow_pass.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace skin {

ShadowProjection fitShadowProjection(const glm::vec3& direction_to_light, double radius_m,
                                     int shadow_map_size) {
  const glm::dvec3 dir = glm::normalize(glm::dvec3(direction_to_light));
  const glm::dvec3 up = std::abs(dir.y) < 0.99 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const double r = radius_m * 1.05;
  const glm::dmat4 view = glm::lookAt(dir * (2.0 * r), glm::dvec3(0.0), up);
  const glm::dmat4 projection = glm::ortho(-r, r, -r, r, 0.0, 4.0 * r);
  ShadowProjection result;
  result.head_to_light_clip = projection * view;
  const glm::dmat4 to_texture = glm::translate(glm::dmat4(1.0), glm::dvec3(0.5)) *
                                glm::scale(glm::dmat4(1.0), glm::dvec3(0.5));
  result.head_to_shadow = to_texture * result.head_to_light_clip;
  result.texel_m = 2.0 * r / shadow_map_size;
  return result;
}

ShadowPass::ShadowPass() : program_("shadow.vert", "shadow.frag") {}

void ShadowPass::run(const DepthTarget& target, const std::vector<MeshDraw>& casters) const {
  target.bindForDrawing();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);  // both faces: thin parts (ears) must cast from either side
  glClearDepthf(1.0f);
  glDisable(GL_BLEND);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);  // hair opacity 0: nothing translucent in the way
  glClear(target.hasHairOpacity() ? (GL_DEPTH_BUFFER_BIT | GL_COLOR_BUFFER_BIT)
                                  : GL_DEPTH_BUFFER_BIT);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);  // opaque casters write depth only
  // Slope-scaled bias against acne on surfaces at grazing angles to the light; the lookup
  // also offsets along the normal (see texture_space.vert).
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
  program_.use();
  for (const MeshDraw& draw : casters) {
    if (draw.role == MeshRole::kHair) continue;  // translucent: the hair shadow pass
    program_.set("u_object_to_light_clip", draw.object_to_light_clip);
    draw.mesh->draw();
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  checkGl("shadow pass");
}

}  // namespace skin
