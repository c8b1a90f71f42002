#version 300 es
// Paper step 3: one Poisson-disc blur pass over the light map. The disc radius is the pass's
// radius in millimetres times the kernel-size map's multiplier, turned into texels by the
// stretch map. Taps are normalised by the coverage they land on (the light map is stored
// premultiplied by coverage), so gutters never pull black into a chart. The first pass also
// dilates: texels just outside a chart copy their nearest covered neighbours, so bilinear
// lookups at seams in the final pass see skin, not black.
//
// The passes form d'Eon's sum of Gaussians: each pass's result is a stage of growing variance,
// and the diffuse light is a weighted sum of the stages, per channel. With u_write_sum the pass
// also writes that running sum to a second target: the previous sum plus this stage's share
// (the first pass starts it from its own input, stage 0).
precision highp float;

// The tap arrays' size is PoissonBlurPass::kMaxTaps, injected by the pass as a define.
#ifndef MAX_TAPS
#error MAX_TAPS must come from C++ (PoissonBlurPass kMaxTaps) as a define
#endif

uniform highp sampler2D u_source;
uniform mediump sampler2D u_stretch;  // r, g: encoded mm per texel along u, v; a: chart coverage
uniform bool u_use_kernel_map;
uniform mediump sampler2D u_kernel_size;  // r: 8-bit multiplier, 128 = 1x
uniform float u_constant_multiplier;

uniform int u_tap_count;
uniform vec2 u_taps[MAX_TAPS];          // unit-disc offsets, tap 0 is the centre
uniform vec3 u_tap_weights[MAX_TAPS];   // per-channel weights (RGB scatter differently)
uniform float u_radius_mm;
// Levels: the source and the target are each used over (0,0)..(size, size) of a possibly larger
// allocation, and the source may be finer than the target. "Used uv" runs 0..1 over the used
// square; the source's texture coordinates are used uv * u_source_scale.
uniform bool u_same_size;              // source and target texels coincide: texelFetch
uniform int u_target_size;             // texels in use, per side
uniform vec2 u_frag_to_used_uv;        // 1 / u_target_size
uniform vec2 u_frag_to_source_uv;      // u_source_scale / u_target_size
uniform vec2 u_source_uv_min;          // the used area's outermost texel centres: taps are
uniform vec2 u_source_uv_max;          // clamped there, never reading a stale outside
uniform float u_stretch_size;          // texels of the stretch map's raster, per side
// u_radius_mm * u_source_scale / u_stretch_size: mm per stretch texel -> source coordinates
// in one uniform, no overflow.
uniform vec2 u_radius_mm_texel_size;

uniform bool u_dilate;
uniform int u_dilate_texels;

uniform bool u_write_sum;
uniform bool u_first_stage;          // no previous sum: start it from the input (stage 0)
uniform highp sampler2D u_sum_source;  // the sum of stages before this pass
uniform vec3 u_source_weight;        // weight of stage 0 (first pass only)
uniform vec3 u_stage_weight;         // weight of this pass's result

layout(location = 0) out vec4 o_light;
layout(location = 1) out vec4 o_sum;

#include "fp16_store.glsl"

// The source at target texel `texel` (clamped to the used area): the texel itself when the
// levels coincide, else a bilinear lookup at the target texel's centre.
vec4 sourceAt(ivec2 texel) {
  ivec2 clamped = clamp(texel, ivec2(0), ivec2(u_target_size - 1));
  if (u_same_size) return texelFetch(u_source, clamped, 0);
  vec2 uv = (vec2(clamped) + 0.5) * u_frag_to_source_uv;
  return texture(u_source, clamp(uv, u_source_uv_min, u_source_uv_max));
}

vec4 dilated(ivec2 texel) {
  for (int r = 1; r <= 16; ++r) {
    if (r > u_dilate_texels) break;
    vec4 sum = vec4(0.0);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        vec4 s = sourceAt(texel + ivec2(dx, dy) * r);
        // Coverage divided out: a coarse level's border texel is part chart, part gutter.
        if (s.a > 0.5) sum += vec4(s.rgb / s.a, 1.0);
      }
    }
    if (sum.a > 0.0) return vec4(sum.rgb / sum.a, 1.0);
  }
  return vec4(0.0);
}

// The texel's stage value with coverage divided out (the irradiance pass premultiplies).
vec3 unpremultiplied(vec4 v) {
  return v.a > 0.0 ? v.rgb / v.a : vec3(0.0);
}

vec4 blurred(ivec2 texel, vec4 centre, vec4 stretch) {
  if (centre.a < 0.5) return u_dilate ? dilated(texel) : centre;
  if (stretch.a < 0.5) {
    // A texel dilated by an earlier pass: outside every chart, it has no skin scale. It only
    // serves bilinear lookups at seams, so it keeps its value.
    return centre;
  }
  vec2 uv = gl_FragCoord.xy * u_frag_to_source_uv;
  float multiplier = u_use_kernel_map
                         ? texture(u_kernel_size, gl_FragCoord.xy * u_frag_to_used_uv).r *
                               (255.0 / 128.0)
                         : u_constant_multiplier;
  vec2 mm_per_texel = exp2(stretch.rg * 20.0 - 10.0);
  vec2 uv_per_unit = u_radius_mm_texel_size * (multiplier / mm_per_texel);

  vec3 sum = vec3(0.0);
  vec3 weight = vec3(0.0);
  for (int i = 0; i < MAX_TAPS; ++i) {
    if (i >= u_tap_count) break;
    vec4 s = texture(u_source, clamp(uv + u_taps[i] * uv_per_unit, u_source_uv_min,
                                     u_source_uv_max));
    sum += u_tap_weights[i] * s.rgb;
    weight += u_tap_weights[i] * s.a;
  }
  return vec4(sum / max(weight, vec3(1e-6)), 1.0);
}

void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  vec4 centre = sourceAt(texel);
  // The stretch map's texel under this texel's centre (nearest: its gutters are not skin).
  vec4 stretch = texelFetch(
      u_stretch, ivec2(gl_FragCoord.xy * u_frag_to_used_uv * u_stretch_size), 0);
  vec4 stage = blurred(texel, centre, stretch);
  o_light = storable(stage);
  if (!u_write_sum) {
    o_sum = vec4(0.0);
    return;
  }
  // Texels the blur leaves alone (gutters, dilated texels) have the same value in every
  // stage, and the weights sum to 1: their sum is that value, exactly.
  bool blurred_here = centre.a >= 0.5 && stretch.a >= 0.5;
  if (!blurred_here) {
    o_sum = u_first_stage ? o_light : texelFetch(u_sum_source, texel, 0);
    return;
  }
  vec3 before = u_first_stage ? u_source_weight * unpremultiplied(centre)
                              : texelFetch(u_sum_source, texel, 0).rgb;
  o_sum = storable(vec4(before + u_stage_weight * stage.rgb, 1.0));
}
