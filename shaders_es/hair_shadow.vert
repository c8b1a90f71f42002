#version 300 es
// Translucent shadows (hybrid projective method): hair cards drawn from the light into the
// shadow target after the opaque casters.
precision highp float;

layout(location = 0) in vec3 a_position;
layout(location = 3) in vec2 a_uv0;

uniform mat4 u_object_to_light_clip;

out vec2 v_uv0;

void main() {
  v_uv0 = a_uv0;
  gl_Position = u_object_to_light_clip * vec4(a_position, 1.0);
}
