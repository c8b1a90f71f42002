#version 300 es
// Paper step 1 + 2: diffuse irradiance per light-map texel, the shadow-casting light dimmed
// by the shadow map (and tinted by translucent hair), plus the unshadowed sky/ground ambient
// scaled by the occlusion map, so the blur scatters the ambient like the rest. Stored
// premultiplied by coverage (alpha = 1 where a chart covers the texel, cleared to 0 elsewhere)
// so the blur can tell charts from gutters.
precision highp float;
precision highp sampler2DShadow;

#include "lighting.glsl"

// Light maps in RGBA8 store irradiance * scale to keep headroom above 1.
uniform float u_encode_scale;

in vec3 v_position_head;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv0;
in vec4 v_shadow_coord;

out vec4 o_irradiance;

#include "fp16_store.glsl"

void main() {
  vec3 n = shadingNormal(v_normal, v_tangent, v_uv0, false);
  vec3 irradiance = vec3(0.0);
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_light_count) break;
    float n_dot_l = max(dot(n, u_light_direction[i]), 0.0);
    vec3 visibility = (i == u_shadow_light) ? shadowTransmittance(v_shadow_coord) : vec3(1.0);
    irradiance += u_light_radiance[i] * visibility * n_dot_l;
  }
  irradiance += ambientIrradiance(n) * ambientOcclusion(v_uv0);
  o_irradiance = storable(vec4(irradiance * u_encode_scale, 1.0));
}
