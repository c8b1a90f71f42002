#version 300 es
// The fetch-rate yardstick: one filtered tap per texel, the unit a Poisson blur pass spends
// (tap count) times. Sampled with texture(), not texelFetch(), because the blur's taps go
// through the bilinear filter too; at the texel centre the filter returns the texel exactly.
precision highp float;

uniform highp sampler2D u_source;
uniform vec2 u_texel_size;  // 1 / light-map size

out vec4 o_light;

#include "fp16_store.glsl"

void main() {
  o_light = storable(texture(u_source, gl_FragCoord.xy * u_texel_size));
}
