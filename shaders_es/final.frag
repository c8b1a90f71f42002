#version 300 es
// Paper step 4: albedo x blurred irradiance for diffuse, plus a Kelemen/Szirmay-Kalos
// specular lobe per light. The shadow-casting light's specular is attenuated by the blurred
// light map's luminance (how much of that light's unshadowed irradiance survived), so no
// second shadow lookup or shadow blur is needed. Objects without a light map (the plain
// technique, the baseline a user would pick instead; eyes, teeth, hair) get direct Lambert
// with the shadow map instead, plus the sky/ground ambient (which the light map already holds
// for skin draws). Hair is alpha-blended over the rest.
// With u_per_pixel (the view-sized pipeline, issue 14) a skin draw computes stage 0 of d'Eon's
// sum itself, where the normal map and the shadow map are sharp, plus the stages folded into it
// (narrower than a screen pixel: the same irradiance with the shadow filtered wider), and reads
// only the blurred stages from texture space, each from its own level.
precision highp float;
precision highp sampler2DShadow;

#include "lighting.glsl"

#ifndef MAX_TEXTURE_STAGES
#error MAX_TEXTURE_STAGES must come from C++ (kMaxTextureStages in passes/final_pass.hpp)
#endif
#ifndef FOLDED_SHADOW_TAPS
#error FOLDED_SHADOW_TAPS must come from C++ (kFoldedShadowTaps in passes/final_pass.hpp)
#endif

const float kPi = 3.14159265358979;

uniform vec3 u_camera_position_head;
uniform vec4 u_base_color;
uniform bool u_has_albedo;
uniform mediump sampler2D u_albedo;  // SRGB8_ALPHA8: decoded to linear by the sampler
uniform float u_roughness;
uniform float u_specular_intensity;
uniform bool u_has_specular_map;
uniform mediump sampler2D u_specular_map;

uniform bool u_use_light_map;
uniform highp sampler2D u_light_map;
uniform float u_light_map_decode;  // 1 / the irradiance pass's encode scale
uniform vec2 u_light_map_uv_scale; // light-map uv -> u_light_map's coordinates (a viewport of it)
// Stage 0 per pixel (FinalInputs::per_pixel): weights per channel, with the texture stages'
// summing to 1.
uniform bool u_per_pixel;
uniform vec3 u_sharp_weight;
uniform vec3 u_folded_weight;
uniform bool u_folded_filter;  // the folded term's shadow differs from the sharp one's
// The folded shadow filter's taps, shadow-map uv offsets: equal weights, their second moment
// sigma^2 in every direction (foldedShadowTapOffsets()), each tap the hardware 2x2 PCF.
uniform vec2 u_folded_tap_offsets[FOLDED_SHADOW_TAPS];
uniform int u_texture_stage_count;
uniform highp sampler2D u_texture_stage[MAX_TEXTURE_STAGES];  // rgb * encode, a = coverage
uniform vec2 u_texture_stage_uv_scale[MAX_TEXTURE_STAGES];
uniform vec3 u_texture_stage_weight[MAX_TEXTURE_STAGES];
// The shadow caster's specular: the per-pixel shadow instead of the light map's luminance.
uniform bool u_specular_shadow_per_pixel;
uniform float u_exposure;
uniform bool u_preintegrated;      // skin drawn without a light map, when a LUT is given
uniform mediump sampler2D u_preintegrated_lut;  // u = N.L * 0.5 + 0.5, v = curvature
uniform vec2 u_lut_curvature_range;             // 1/mm at v = 0 and v = 1
uniform bool u_alpha_blend;        // hair: output the albedo's alpha for blending
// Measurement only (bench, --diffuse-only): no specular, and the linear value itself, neither
// tone mapped nor encoded, into a float target, so the diffuse model can be compared alone.
uniform bool u_diffuse_only;
uniform bool u_linear_output;
uniform float u_alpha_cutoff;

in vec3 v_position_head;
in vec3 v_normal;
in vec4 v_tangent;
centroid in vec2 v_uv0;
centroid in vec2 v_light_map_uv;
in vec4 v_shadow_coord;

out vec4 o_color;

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

// Blurred stage i, coverage-normalised (bilinear filtering at chart borders mixes in gutter
// texels, whose coverage is 0), times its weight. GLSL ES 3.00 indexes sampler arrays only with
// constant expressions, hence a macro per stage rather than a loop; stages past the count are
// never sampled (their units may hold nothing).
#define ADD_TEXTURE_STAGE(i, sum)                                                         \
  if (i < u_texture_stage_count) {                                                        \
    vec4 stage = texture(u_texture_stage[i], v_light_map_uv * u_texture_stage_uv_scale[i]); \
    sum += u_texture_stage_weight[i] * (stage.rgb / max(stage.a, 1e-4));                  \
  }

vec3 blurredStages() {
  vec3 sum = vec3(0.0);
#if MAX_TEXTURE_STAGES > 6
#error final.frag reads at most 6 texture stages: add ADD_TEXTURE_STAGE lines
#endif
#if MAX_TEXTURE_STAGES > 0
  ADD_TEXTURE_STAGE(0, sum)
#endif
#if MAX_TEXTURE_STAGES > 1
  ADD_TEXTURE_STAGE(1, sum)
#endif
#if MAX_TEXTURE_STAGES > 2
  ADD_TEXTURE_STAGE(2, sum)
#endif
#if MAX_TEXTURE_STAGES > 3
  ADD_TEXTURE_STAGE(3, sum)
#endif
#if MAX_TEXTURE_STAGES > 4
  ADD_TEXTURE_STAGE(4, sum)
#endif
#if MAX_TEXTURE_STAGES > 5
  ADD_TEXTURE_STAGE(5, sum)
#endif
  return sum * u_light_map_decode;
}

// The shadow caster's transmittance filtered by a Gaussian wider than the hardware PCF: the
// mean over the folded taps, each a PCF lookup (with the hair's opacity) at an offset.
vec3 foldedShadowTransmittance(vec4 shadow_coord) {
  vec3 sum = vec3(0.0);
  for (int i = 0; i < FOLDED_SHADOW_TAPS; ++i) {
    vec4 coord = shadow_coord;
    coord.xy += u_folded_tap_offsets[i] * shadow_coord.w;
    sum += shadowTransmittance(coord);
  }
  return sum * (1.0 / float(FOLDED_SHADOW_TAPS));
}

void main() {
  vec3 n = shadingNormal(v_normal, v_tangent, v_uv0, !gl_FrontFacing);
  vec3 v = normalize(u_camera_position_head - v_position_head);
  vec4 base = u_base_color;
  if (u_has_albedo) base *= texture(u_albedo, v_uv0);
  if (!u_alpha_blend && base.a < u_alpha_cutoff) discard;
  vec3 albedo = base.rgb;
  float rho_s = u_specular_intensity;
  if (u_has_specular_map) rho_s *= texture(u_specular_map, v_uv0).r;

  vec3 irradiance = vec3(0.0);
  vec3 key_visibility = vec3(1.0);
  // The ambient this point receives, occlusion applied: in the light map already for skin
  // draws (the irradiance pass added it before the blur), added directly otherwise.
  vec3 ambient = ambientIrradiance(n) * ambientOcclusion(v_uv0);
  if (u_use_light_map) {
    vec3 sharp_visibility = vec3(1.0);
    if (u_shadow_light >= 0 && (u_per_pixel || u_specular_shadow_per_pixel)) {
      sharp_visibility = shadowTransmittance(v_shadow_coord);
    }
    if (u_per_pixel) {
      // Stage 0 as irradiance.frag would store it here (the folded term: the same, its shadow
      // filtered wider), plus the blurred stages.
      vec3 shadow_caster;
      vec3 unshadowed;
      directIrradianceSplit(n, shadow_caster, unshadowed);
      unshadowed += ambient;
      vec3 folded_visibility = sharp_visibility;
      if (u_folded_filter && u_shadow_light >= 0) {
        folded_visibility = foldedShadowTransmittance(v_shadow_coord);
      }
      irradiance = (u_sharp_weight + u_folded_weight) * unshadowed +
                   shadow_caster * (u_sharp_weight * sharp_visibility +
                                    u_folded_weight * folded_visibility) +
                   blurredStages();
    } else {
      vec4 stored = texture(u_light_map, v_light_map_uv * u_light_map_uv_scale);
      // Normalise by coverage: at chart borders bilinear filtering mixes in gutter texels.
      irradiance = stored.rgb / max(stored.a, 1e-4) * u_light_map_decode;
    }
    if (u_shadow_light >= 0 && u_specular_shadow_per_pixel) {
      key_visibility = sharp_visibility;
    } else if (u_shadow_light >= 0) {
      // The shadow caster's share of the diffuse irradiance (blurred, for the light map), over
      // its unshadowed irradiance.
      float unshadowed_key = 0.0;
      // The ambient is in the light map too, never shadowed: it is not the key's share.
      float unshadowed_others = luminance(ambient);
      for (int i = 0; i < MAX_LIGHTS; ++i) {
        if (i >= u_light_count) break;
        float e = luminance(u_light_radiance[i]) * max(dot(n, u_light_direction[i]), 0.0);
        if (i == u_shadow_light) {
          unshadowed_key += e;
        } else {
          unshadowed_others += e;
        }
      }
      key_visibility = vec3(unshadowed_key > 1e-6
                                ? clamp((luminance(irradiance) - unshadowed_others) / unshadowed_key,
                                        0.0, 1.0)
                                : 0.0);
    }
  } else {
    if (u_shadow_light >= 0) key_visibility = shadowTransmittance(v_shadow_coord);
    // Pre-integrated skin: curvature 1/r from how fast the normal turns per millimetre of
    // surface across the pixel (Penner & Borshukov), then the profile's ring integral.
    float lut_v = 0.0;
    if (u_preintegrated) {
      float curvature = length(fwidth(n)) / max(length(fwidth(v_position_head * 1000.0)), 1e-6);
      lut_v = clamp((curvature - u_lut_curvature_range.x) /
                        (u_lut_curvature_range.y - u_lut_curvature_range.x), 0.0, 1.0);
    }
    for (int i = 0; i < MAX_LIGHTS; ++i) {
      if (i >= u_light_count) break;
      vec3 visibility = (i == u_shadow_light) ? key_visibility : vec3(1.0);
      float n_dot_l = dot(n, u_light_direction[i]);
      vec3 diffuse = u_preintegrated
                         ? texture(u_preintegrated_lut, vec2(n_dot_l * 0.5 + 0.5, lut_v)).rgb
                         : vec3(max(n_dot_l, 0.0));
      irradiance += u_light_radiance[i] * visibility * diffuse;
    }
    // No curvature lookup for the ambient, pre-integrated or not: its irradiance is a constant
    // plus a term linear in N (first-order SH), with no terminator for scattering to soften.
    // The profile's ring integral leaves the constant as it is and scales the linear term by
    // the ring's mean cos(x) under the profile: for red 0.999 at r = 10 mm, 0.995 at 5 mm,
    // 0.92 on the 1 mm rim of an ear (green and blue closer to 1), of half the sky-ground
    // difference: not worth a texture fetch.
    irradiance += ambient;
  }

  vec3 specular = vec3(0.0);
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_light_count || u_diffuse_only) break;
    vec3 visibility = (i == u_shadow_light) ? key_visibility : vec3(1.0);
    specular += u_light_radiance[i] * visibility *
                kelemenSzirmayKalos(n, u_light_direction[i], v, u_roughness, rho_s);
  }
  vec3 color = (albedo * irradiance + specular) * u_exposure;
  vec3 stored = u_linear_output ? color : srgbEncode(toneMap(color));
  o_color = vec4(stored, u_alpha_blend ? base.a : 1.0);
}
