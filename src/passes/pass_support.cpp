#include "passes/pass_support.hpp"

#include "gl/gl.hpp"
#include "gl/program.hpp"

namespace skin {

void useCullMask(bool enabled) {
  if (enabled) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_EQUAL);
    glDepthMask(GL_FALSE);
  } else {
    glDisable(GL_DEPTH_TEST);
  }
}

void beginTextureSpaceRaster(const RenderTarget& target, bool cull_mask) {
  target.bindForDrawing();
  // UV charts may be wound either way, and every covered texel must be shaded exactly once.
  glDisable(GL_CULL_FACE);
  useCullMask(cull_mask);
  glDisable(GL_BLEND);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

void setLightingUniforms(const Program& program, const Lighting& lighting) {
  program.set("u_light_count", lighting.count);
  glUniform3fv(program.uniform("u_light_direction"), kMaxLights, &lighting.direction[0].x);
  glUniform3fv(program.uniform("u_light_radiance"), kMaxLights, &lighting.radiance[0].x);
  program.set("u_shadow_light", lighting.shadow_map ? lighting.shadow_light : -1);
  program.set("u_shadow_map", unit::kShadowMap);
  if (lighting.shadow_map) lighting.shadow_map->texture().bind(unit::kShadowMap);
  const bool hair = lighting.shadow_map && lighting.hair_shadow;
  program.set("u_has_hair_shadow", hair ? 1 : 0);
  program.set("u_hair_opacity", unit::kHairOpacity);
  if (hair) lighting.shadow_map->hairOpacity().bind(unit::kHairOpacity);
  program.set("u_ambient_sky", lighting.ambient.sky_irradiance);
  program.set("u_ambient_ground", lighting.ambient.ground_irradiance);
  program.set("u_ambient_up", lighting.ambient.up);
}

void setMeshUniforms(const Program& program, const MeshDraw& draw) {
  program.set("u_object_to_head", draw.object_to_head);
  program.set("u_normal_matrix", draw.normal_matrix);
  program.set("u_object_to_shadow", draw.object_to_shadow);
  program.set("u_shadow_normal_offset", draw.shadow_normal_offset);
  const MaterialTextures& m = draw.material;
  program.set("u_has_normal_map", m.normal_map ? 1 : 0);
  program.set("u_normal_map", unit::kNormalMap);
  program.set("u_normal_scale", m.normal_scale);
  if (m.normal_map) m.normal_map->bind(unit::kNormalMap);
  program.set("u_has_occlusion_map", m.occlusion_map ? 1 : 0);
  program.set("u_occlusion_map", unit::kOcclusion);
  program.set("u_occlusion_strength", m.occlusion_strength);
  if (m.occlusion_map) m.occlusion_map->bind(unit::kOcclusion);
}

}  // namespace skin
