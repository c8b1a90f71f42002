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
  vec3 view_direction = normalize(to_camera);
  float facing = dot(normalize(v_normal), view_direction);
  // The final pass shows a triangle by its own plane, not by its interpolated normal: near the
  // silhouette a triangle can face the camera while its smooth normal faces away by more than the
  // margin, and the final image (most of all its MSAA samples, which reach the silhouette's thin
  // triangles) would read texels this pass dropped. So a texel is also kept while its triangle's
  // plane faces the camera. Here the position is affine in window x, y (texture space), so its
  // derivatives span the triangle's plane; the smooth normal picks the outward side.
  vec3 face_normal = cross(dFdx(v_position_head), dFdy(v_position_head));
  if (dot(face_normal, v_normal) < 0.0) face_normal = -face_normal;
  float face_facing = dot(normalize(face_normal), view_direction);
  // NaN normals (and degenerate triangles' zero planes) fail both comparisons and are culled.
  if (!(facing > -u_cull_margin) && !(face_facing > -u_cull_margin)) discard;
  o_unused = vec4(0.0);
}
