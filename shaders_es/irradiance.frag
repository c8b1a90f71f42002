#version 300 es
// Paper step 1 + 2: diffuse irradiance per light-map texel, the shadow-casting light dimmed
// by the shadow map. Stored premultiplied by coverage (alpha = 1 where a chart covers the
// texel, cleared to 0 elsewhere) so the blur can tell charts from gutters.
precision highp float;
precision highp sampler2DShadow;

const int kMaxLights = 4;

uniform int u_light_count;
uniform vec3 u_light_direction[kMaxLights];  // head frame, towards the light, unit length
uniform vec3 u_light_radiance[kMaxLights];   // colour * intensity, linear
uniform int u_shadow_light;                  // index of the shadow caster, -1 for none
uniform sampler2DShadow u_shadow_map;

uniform bool u_has_normal_map;
uniform mediump sampler2D u_normal_map;
uniform float u_normal_scale;

// Light maps in RGBA8 store irradiance * scale to keep headroom above 1.
uniform float u_encode_scale;

in vec3 v_position_head;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv0;
in vec4 v_shadow_coord;

out vec4 o_irradiance;

vec3 shadingNormal() {
  vec3 n = v_normal;
  float len = length(n);
  // A zero or NaN normal must not poison the light map: fall back to "facing nothing".
  if (!(len > 1e-8)) return vec3(0.0);
  n /= len;
  if (!u_has_normal_map) return n;
  vec3 t = v_tangent.xyz - n * dot(n, v_tangent.xyz);
  float tlen = length(t);
  if (!(tlen > 1e-8)) return n;
  t /= tlen;
  vec3 b = cross(n, t) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
  vec3 m = texture(u_normal_map, v_uv0).xyz * 2.0 - 1.0;
  m.xy *= u_normal_scale;
  vec3 mapped = mat3(t, b, n) * m;
  float mlen = length(mapped);
  return mlen > 1e-8 ? mapped / mlen : n;
}

float shadowVisibility() {
  vec3 coord = v_shadow_coord.xyz / v_shadow_coord.w;
  // Outside the shadow map's frustum nothing is known to occlude: lit.
  if (any(lessThan(coord, vec3(0.0))) || any(greaterThan(coord, vec3(1.0)))) return 1.0;
  return texture(u_shadow_map, coord);
}

void main() {
  vec3 n = shadingNormal();
  vec3 irradiance = vec3(0.0);
  for (int i = 0; i < kMaxLights; ++i) {
    if (i >= u_light_count) break;
    float n_dot_l = max(dot(n, u_light_direction[i]), 0.0);
    float visibility = (i == u_shadow_light) ? shadowVisibility() : 1.0;
    irradiance += u_light_radiance[i] * (n_dot_l * visibility);
  }
  o_irradiance = vec4(irradiance * u_encode_scale, 1.0);
}
