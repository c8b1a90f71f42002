#version 300 es
// Issue 14: one 2x coarser level of the light map. The light map holds irradiance
// premultiplied by chart coverage (a), so the plain mean of a 2x2 block is already the
// coverage-weighted one: rgb / a of the result is sum(a_i c_i) / sum(a_i), gutter texels
// (a = 0) add nothing, and a block half on a chart keeps the chart's value with a = 1/2. The
// block lies inside the source's used square (its size is even), so nothing stale is read.
precision highp float;

uniform highp sampler2D u_source;

out vec4 o_level;

#include "fp16_store.glsl"

void main() {
  ivec2 corner = ivec2(gl_FragCoord.xy) * 2;
  vec4 sum = texelFetch(u_source, corner, 0) + texelFetch(u_source, corner + ivec2(1, 0), 0) +
             texelFetch(u_source, corner + ivec2(0, 1), 0) +
             texelFetch(u_source, corner + ivec2(1, 1), 0);
  o_level = storable(0.25 * sum);
}
