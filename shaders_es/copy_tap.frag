#version 300 es
// The fetch-rate yardstick: one filtered tap per texel, the unit a Poisson blur pass spends
// (tap count) times. Sampled with texture(), not texelFetch(), because the blur's taps go
// through the bilinear filter too; at the texel centre the filter returns the texel exactly.
precision highp float;

uniform highp sampler2D u_source;
uniform vec2 u_texel_size;  // 1 / light-map size

out vec4 o_light;

// As poisson_blur.frag: round to the nearest fp16 so a truncating store stays exact.
vec4 storable(vec4 v) {
#ifdef LIGHT_MAP_HALF_FLOAT
  v = min(v, vec4(65504.0));
  return vec4(unpackHalf2x16(packHalf2x16(v.rg)), unpackHalf2x16(packHalf2x16(v.ba)));
#else
  return v;
#endif
}

void main() {
  o_light = storable(texture(u_source, gl_FragCoord.xy * u_texel_size));
}
