#version 300 es
// Paper step 2: depth of the opaque casters from the shadow-casting light.
precision highp float;

layout(location = 0) in vec3 a_position;

uniform mat4 u_object_to_light_clip;

void main() { gl_Position = u_object_to_light_clip * vec4(a_position, 1.0); }
