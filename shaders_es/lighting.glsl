// Shared by irradiance.frag and final.frag (inlined by cmake/embed_shaders.py): the lights, the
// shading normal and the shadow caster's visibility through opaque and translucent casters.
// The light arrays' size is kMaxLights (passes/pass_inputs.hpp), injected by the passes as a
// define so the two cannot drift.
#ifndef MAX_LIGHTS
#error MAX_LIGHTS must come from C++ (kMaxLights in passes/pass_inputs.hpp) as a define
#endif

uniform int u_light_count;
uniform vec3 u_light_direction[MAX_LIGHTS];  // head frame, towards the light, unit length
uniform vec3 u_light_radiance[MAX_LIGHTS];   // colour * intensity, linear
uniform int u_shadow_light;                  // index of the shadow caster, -1 for none
uniform highp sampler2DShadow u_shadow_map;
uniform bool u_has_hair_shadow;
uniform mediump sampler2D u_hair_opacity;    // coloured opacity of hair, RGB, additive

// Sky/ground ambient (scene.hpp's AmbientLight): irradiance linear in N.up, a first-order
// spherical-harmonic environment. Unshadowed; zero sky and ground when the scene has none.
uniform vec3 u_ambient_sky;     // on a surface facing u_ambient_up, linear
uniform vec3 u_ambient_ground;  // on a surface facing away from it
uniform vec3 u_ambient_up;      // head frame, unit length
// glTF occlusionTexture: scales the ambient term only (the lights' occlusion is the shadow).
uniform bool u_has_occlusion_map;
uniform mediump sampler2D u_occlusion_map;  // linear, red channel
uniform float u_occlusion_strength;

uniform bool u_has_normal_map;
uniform mediump sampler2D u_normal_map;
uniform float u_normal_scale;

// The interpolated normal, through the normal map when there is one. A zero or NaN normal
// must not poison the image: it becomes "facing nothing".
vec3 shadingNormal(vec3 normal, vec4 tangent, vec2 uv, bool flip) {
  float len = length(normal);
  if (!(len > 1e-8)) return vec3(0.0);
  vec3 n = normal / len;
  if (flip) n = -n;
  if (!u_has_normal_map) return n;
  vec3 t = tangent.xyz - n * dot(n, tangent.xyz);
  float tlen = length(t);
  if (!(tlen > 1e-8)) return n;
  t /= tlen;
  vec3 b = cross(n, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
  vec3 m = texture(u_normal_map, uv).xyz * 2.0 - 1.0;
  m.xy *= u_normal_scale;
  vec3 mapped = mat3(t, b, n) * m;
  float mlen = length(mapped);
  return mlen > 1e-8 ? mapped / mlen : n;
}

// Light of the shadow caster that reaches this point, per channel: 0 in opaque shadow, else
// 1 - the hair's coloured opacity in front of it. Outside the shadow map nothing is known to
// occlude: lit.
vec3 shadowTransmittance(vec4 shadow_coord) {
  vec3 coord = shadow_coord.xyz / shadow_coord.w;
  if (any(lessThan(coord, vec3(0.0))) || any(greaterThan(coord, vec3(1.0)))) return vec3(1.0);
  vec3 t = vec3(texture(u_shadow_map, coord));
  if (u_has_hair_shadow) t *= clamp(vec3(1.0) - texture(u_hair_opacity, coord.xy).rgb, 0.0, 1.0);
  return t;
}

// The ambient irradiance on unit normal `n` (the same closed form as AmbientLight::irradiance).
vec3 ambientIrradiance(vec3 n) {
  float sky_weight = 0.5 + 0.5 * dot(n, u_ambient_up);
  return u_ambient_ground + (u_ambient_sky - u_ambient_ground) * sky_weight;
}

// glTF's occlusion: 1 + strength * (sample - 1); 1 without a map.
float ambientOcclusion(vec2 uv) {
  if (!u_has_occlusion_map) return 1.0;
  return 1.0 + u_occlusion_strength * (texture(u_occlusion_map, uv).r - 1.0);
}

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

// The lights' unshadowed irradiance on unit normal `n`, split into the shadow caster's share
// (zero when there is none) and the other lights' (the final pass's per-pixel stage 0 shadows
// only the first, with a filter of its own; the sum, the caster's share times its
// shadowTransmittance, is what irradiance.frag stores without the ambient).
void directIrradianceSplit(vec3 n, out vec3 shadow_caster, out vec3 others) {
  shadow_caster = vec3(0.0);
  others = vec3(0.0);
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_light_count) break;
    vec3 e = u_light_radiance[i] * max(dot(n, u_light_direction[i]), 0.0);
    if (i == u_shadow_light) {
      shadow_caster += e;
    } else {
      others += e;
    }
  }
}
