#version 300 es
// Each hair layer adds its coloured opacity, alpha * (1 - colour), to the shadow target's
// RGB (blend ONE, ONE; depth test against the opaque casters, no depth write). A receiver not
// in opaque shadow keeps 1 - opacity of its light per channel: dark hair blocks, fair hair tints.
precision mediump float;

uniform vec4 u_base_color;
uniform bool u_has_albedo;
uniform mediump sampler2D u_albedo;

in vec2 v_uv0;

out vec4 o_opacity;

void main() {
  vec4 c = u_base_color;
  if (u_has_albedo) c *= texture(u_albedo, v_uv0);
  o_opacity = vec4(c.a * (vec3(1.0) - c.rgb), 0.0);
}
