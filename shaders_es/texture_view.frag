#version 300 es
// Draws one channel or all of a texture into an 8-bit target for --dump-dir pictures.
precision highp float;

uniform highp sampler2D u_texture;
uniform bool u_single_channel;
uniform vec2 u_target_size;

out vec4 o_color;

void main() {
  vec4 v = texture(u_texture, gl_FragCoord.xy / u_target_size);
  o_color = u_single_channel ? vec4(v.rrr, 1.0) : v;
}
