#version 300 es
// Paper step 4: albedo x blurred irradiance for diffuse, plus a Kelemen/Szirmay-Kalos
// specular lobe per light. The shadow-casting light's specular is attenuated by the blurred
// light map's luminance (how much of that light's unshadowed irradiance survived), so no
// second shadow lookup or shadow blur is needed. TECHNIQUE_PLAIN: the baseline a user would
// pick instead, direct Lambert with the shadow map, no light map.
precision highp float;
precision highp sampler2DShadow;

const int kMaxLights = 4;
const float kPi = 3.14159265358979;

uniform int u_light_count;
uniform vec3 u_light_direction[kMaxLights];
uniform vec3 u_light_radiance[kMaxLights];
uniform int u_shadow_light;
uniform sampler2DShadow u_shadow_map;

uniform vec3 u_camera_position_head;
uniform vec4 u_base_color;
uniform bool u_has_albedo;
uniform mediump sampler2D u_albedo;  // SRGB8_ALPHA8: decoded to linear by the sampler
uniform bool u_has_normal_map;
uniform mediump sampler2D u_normal_map;
uniform float u_normal_scale;
uniform float u_roughness;
uniform float u_specular_intensity;
uniform bool u_has_specular_map;
uniform mediump sampler2D u_specular_map;

uniform highp sampler2D u_light_map;
uniform float u_light_map_decode;  // 1 / the irradiance pass's encode scale
uniform float u_exposure;

in vec3 v_position_head;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv0;
in vec2 v_light_map_uv;
in vec4 v_shadow_coord;

out vec4 o_color;

vec3 shadingNormal() {
  vec3 n = v_normal;
  float len = length(n);
  if (!(len > 1e-8)) return vec3(0.0);
  n /= len;
  if (!gl_FrontFacing) n = -n;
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
  if (any(lessThan(coord, vec3(0.0))) || any(greaterThan(coord, vec3(1.0)))) return 1.0;
  return texture(u_shadow_map, coord);
}

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

// Beckmann distribution.
float beckmann(float n_dot_h, float m) {
  float c2 = n_dot_h * n_dot_h;
  float m2 = m * m;
  return exp((c2 - 1.0) / (c2 * m2)) / (kPi * m2 * c2 * c2);
}

// Kelemen/Szirmay-Kalos specular BRDF times N.L (GPU Gems 3, ch. 14), Schlick Fresnel with
// skin's F0 = 0.028.
float kelemenSzirmayKalos(vec3 n, vec3 l, vec3 v, float m, float rho_s) {
  float n_dot_l = dot(n, l);
  if (!(n_dot_l > 0.0)) return 0.0;
  vec3 h = l + v;
  float hh = dot(h, h);
  if (!(hh > 1e-12)) return 0.0;
  vec3 h_unit = h * inversesqrt(hh);
  float n_dot_h = dot(n, h_unit);
  if (!(n_dot_h > 1e-4)) return 0.0;
  float base = 1.0 - max(dot(v, h_unit), 0.0);
  float fresnel = 0.028 + (1.0 - 0.028) * pow(base, 5.0);
  return n_dot_l * rho_s * max(beckmann(n_dot_h, m) * fresnel / hh, 0.0);
}

// Identity up to 0.8, then a smooth exponential shoulder that approaches 1 (slope 1 at the
// knee): mid-tones stay exactly linear, highlights above 1 roll off instead of clipping.
vec3 toneMap(vec3 x) {
  vec3 over = max(x - 0.8, 0.0);
  return min(x, vec3(0.8)) + 0.2 * (1.0 - exp(-over / 0.2));
}

vec3 srgbEncode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  vec3 low = c * 12.92;
  vec3 high = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
  return mix(low, high, step(vec3(0.0031308), c));
}

void main() {
  vec3 n = shadingNormal();
  vec3 v = normalize(u_camera_position_head - v_position_head);
  vec3 albedo = u_base_color.rgb;
  if (u_has_albedo) albedo *= texture(u_albedo, v_uv0).rgb;
  float rho_s = u_specular_intensity;
  if (u_has_specular_map) rho_s *= texture(u_specular_map, v_uv0).r;

#ifdef TECHNIQUE_PLAIN
  float key_visibility = u_shadow_light >= 0 ? shadowVisibility() : 1.0;
  vec3 irradiance = vec3(0.0);
  for (int i = 0; i < kMaxLights; ++i) {
    if (i >= u_light_count) break;
    float visibility = (i == u_shadow_light) ? key_visibility : 1.0;
    irradiance += u_light_radiance[i] * (max(dot(n, u_light_direction[i]), 0.0) * visibility);
  }
#else
  vec4 stored = texture(u_light_map, v_light_map_uv);
  // Normalise by coverage: at chart borders bilinear filtering mixes in gutter texels.
  vec3 irradiance = stored.rgb / max(stored.a, 1e-4) * u_light_map_decode;
  // The shadow caster's share of the blurred irradiance, over its unshadowed irradiance here.
  float key_visibility = 1.0;
  if (u_shadow_light >= 0) {
    float unshadowed_key = 0.0;
    float unshadowed_others = 0.0;
    for (int i = 0; i < kMaxLights; ++i) {
      if (i >= u_light_count) break;
      float e = luminance(u_light_radiance[i]) * max(dot(n, u_light_direction[i]), 0.0);
      if (i == u_shadow_light) {
        unshadowed_key += e;
      } else {
        unshadowed_others += e;
      }
    }
    key_visibility = unshadowed_key > 1e-6
                         ? clamp((luminance(irradiance) - unshadowed_others) / unshadowed_key,
                                 0.0, 1.0)
                         : 0.0;
  }
#endif

  vec3 specular = vec3(0.0);
  for (int i = 0; i < kMaxLights; ++i) {
    if (i >= u_light_count) break;
    float visibility = (i == u_shadow_light) ? key_visibility : 1.0;
    specular += u_light_radiance[i] *
                (kelemenSzirmayKalos(n, u_light_direction[i], v, u_roughness, rho_s) * visibility);
  }
  vec3 color = (albedo * irradiance + specular) * u_exposure;
  o_color = vec4(srgbEncode(toneMap(color)), 1.0);
}
