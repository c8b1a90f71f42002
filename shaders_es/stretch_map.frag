#version 300 es
// d'Eon's stretch map: how many millimetres of skin one light-map texel spans along u and v
// at this point, so the blur radius (in millimetres) becomes the right number of texels on
// any unwrap. Screen x/y of a texture-space raster are u/v, so the derivatives of the
// interpolated position are exactly the triangle's Jacobian.
precision highp float;

uniform float u_mm_per_unit;  // 1000 for metres

in vec3 v_position_head;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv0;
in vec4 v_shadow_coord;

out vec4 o_stretch;

// log2 encoding over 2^-10 .. 2^10 mm per texel: 8 bits give ~5% steps, plenty for a radius.
float encodeMmPerTexel(float mm) { return clamp((log2(max(mm, 1e-6)) + 10.0) / 20.0, 0.0, 1.0); }

void main() {
  vec3 position_mm = v_position_head * u_mm_per_unit;
  float mm_u = length(dFdx(position_mm));
  float mm_v = length(dFdy(position_mm));
  o_stretch = vec4(encodeMmPerTexel(mm_u), encodeMmPerTexel(mm_v), 0.0, 1.0);
}
