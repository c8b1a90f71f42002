#version 300 es
// Shared by every pass that rasterizes the mesh in texture space (paper step 1): each
// vertex lands at its light-map UV, so each covered texel of the light map is shaded once
// with the surface point that maps to it.
precision highp float;

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_tangent;
layout(location = 3) in vec2 a_uv0;
layout(location = 4) in vec2 a_light_map_uv;

// Object space -> the head's frame (world orientation, origin at the head's centre), so
// texture-space arithmetic keeps its precision however far the head is from the origin.
uniform mat4 u_object_to_head;
uniform mat3 u_normal_matrix;
// Object space -> shadow-map texture coordinates and depth, in [0, 1].
uniform mat4 u_object_to_shadow;
// Normal offset for the shadow lookup, in object units: moves the lookup point off the
// surface by about one shadow texel so lit surfaces do not self-shadow (acne).
uniform float u_shadow_normal_offset;

out vec3 v_position_head;
out vec3 v_normal;
out vec4 v_tangent;
out vec2 v_uv0;
out vec4 v_shadow_coord;

void main() {
  v_position_head = (u_object_to_head * vec4(a_position, 1.0)).xyz;
  v_normal = u_normal_matrix * a_normal;
  v_tangent = vec4(u_normal_matrix * a_tangent.xyz, a_tangent.w);
  v_uv0 = a_uv0;
  v_shadow_coord = u_object_to_shadow * vec4(a_position + a_normal * u_shadow_normal_offset, 1.0);
  // z = -1 is window depth 0 exactly: the cull mask value every later texture-space pass
  // tests for EQUAL.
  gl_Position = vec4(a_light_map_uv * 2.0 - 1.0, -1.0, 1.0);
}
