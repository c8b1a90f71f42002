#version 300 es
// Adds the dilation ring (gutter texels within reach of the first blur pass's dilation, marked
// in the stretch map's blue channel) to the cull mask, so dilation still runs when early-z is on.
precision mediump float;

uniform mediump sampler2D u_stretch;

out vec4 o_unused;

void main() {
  if (texelFetch(u_stretch, ivec2(gl_FragCoord.xy), 0).b < 0.5) discard;
  o_unused = vec4(0.0);
}
