#version 300 es
// Texture-space early-z (paper: "texture-space culling"): writes depth 0 for every light-map
// texel whose surface faces the camera (within a margin past the silhouette), so every later
// texture-space pass, drawn with depth test EQUAL 0, skips the rest in the hardware's early-z.
precision highp float;

uniform vec3 u_camera_position_head;
uniform float u_cull_margin;  // keep texels with dot(N, V) > -margin

in vec3 v_position_head;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv0;
in vec4 v_shadow_coord;

out vec4 o_unused;

void main() {
  vec3 to_camera = u_camera_position_head - v_position_head;
  // Unnormalised is enough for the sign test; the margin needs the cosine, so normalise.
  float facing = dot(normalize(v_normal), normalize(to_camera));
  // NaN normals fail the comparison and are culled (they would shade nothing useful).
  if (!(facing > -u_cull_margin)) discard;
  o_unused = vec4(0.0);
}
