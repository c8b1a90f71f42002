#version 300 es
// Paper step 4: the mesh from the camera.
precision highp float;

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_tangent;
layout(location = 3) in vec2 a_uv0;
layout(location = 4) in vec2 a_light_map_uv;

uniform mat4 u_object_to_head;   // see texture_space.vert
uniform mat3 u_normal_matrix;
uniform mat4 u_object_to_clip;
uniform mat4 u_object_to_shadow;
uniform float u_shadow_normal_offset;

out vec3 v_position_head;
out vec3 v_normal;
out vec4 v_tangent;
centroid out vec2 v_uv0;
centroid out vec2 v_light_map_uv;
out vec4 v_shadow_coord;

void main() {
  v_position_head = (u_object_to_head * vec4(a_position, 1.0)).xyz;
  v_normal = u_normal_matrix * a_normal;
  v_tangent = vec4(u_normal_matrix * a_tangent.xyz, a_tangent.w);
  v_uv0 = a_uv0;
  v_light_map_uv = a_light_map_uv;
  v_shadow_coord = u_object_to_shadow * vec4(a_position + a_normal * u_shadow_normal_offset, 1.0);
  gl_Position = u_object_to_clip * vec4(a_position, 1.0);
}
