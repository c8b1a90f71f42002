// A CPU model of shaders_es/poisson_blur.frag for one texel, written step by step in the
// shader's order so every intermediate can be kept in fp32 (highp; also what llvmpipe does
// with mediump) or rounded to fp16 (mediump on Mali and Adreno). It shows which quantities
// of the blur need highp; test_extremes.cpp checks the fp32 model against the real shader.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "passes/blur_kernel.hpp"

namespace skin::test {

enum class Precision {
  kHighp,                  // fp32
  kMediump,                // fp16, round to nearest, denormals kept
  kMediumpFlushDenormals,  // fp16 with denormals flushed to zero (many GPUs' fp16 ALUs)
};

// Rounds a value to the precision of one shader variable.
struct Arithmetic {
  Precision precision = Precision::kHighp;

  float operator()(float x) const {
    if (precision == Precision::kHighp) return x;
    float h = glm::unpackHalf1x16(glm::packHalf1x16(x));
    if (precision == Precision::kMediumpFlushDenormals && std::abs(h) < kMinNormal) {
      h = std::copysign(0.0f, h);
    }
    return h;
  }
  glm::vec2 operator()(glm::vec2 v) const { return {(*this)(v.x), (*this)(v.y)}; }
  glm::vec3 operator()(glm::vec3 v) const { return {(*this)(v.x), (*this)(v.y), (*this)(v.z)}; }
  glm::vec4 operator()(glm::vec4 v) const {
    return {(*this)(v.x), (*this)(v.y), (*this)(v.z), (*this)(v.w)};
  }

  static constexpr float kMaxHalf = 65504.0f;
  static constexpr float kMinNormal = 6.103515625e-05f;  // 2^-14
};

// What the shader reads: an RGBA light map (premultiplied by coverage, row 0 = v = 0, already
// in its storage precision), the stretch map's encoded values and the kernel multiplier.
struct BlurModelInputs {
  const std::vector<float>* light_map = nullptr;
  int size = 0;
  float stretch_encoded = 0.5f;  // r = g, the stretch map's 8-bit value / 255
  float kernel_encoded = 128.0f / 255.0f;
};

// Bilinear, clamp-to-edge lookup, as texture() on a GL_LINEAR light map does. Filtering runs
// in the sampler's own precision (fp32 here); the result lands in a variable of the shader's.
inline glm::vec4 sampleBilinear(const BlurModelInputs& in, glm::vec2 uv) {
  const float fx = uv.x * in.size - 0.5f, fy = uv.y * in.size - 0.5f;
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float ax = fx - x0f, ay = fy - y0f;
  auto at = [&](float xf, float yf) {
    // Clamp in float first: a tap at an infinite or huge coordinate must not overflow int.
    const int x = static_cast<int>(std::clamp(xf, 0.0f, float(in.size - 1)));
    const int y = static_cast<int>(std::clamp(yf, 0.0f, float(in.size - 1)));
    const float* t = &(*in.light_map)[(static_cast<std::size_t>(y) * in.size + x) * 4];
    return glm::vec4(t[0], t[1], t[2], t[3]);
  };
  if (!std::isfinite(fx) || !std::isfinite(fy)) return glm::vec4(NAN);
  return glm::mix(glm::mix(at(x0f, y0f), at(x0f + 1, y0f), ax),
                  glm::mix(at(x0f, y0f + 1), at(x0f + 1, y0f + 1), ax), ay);
}

// Every quantity the blur computes for one covered texel, for inspection.
struct BlurModelTrace {
  glm::vec2 uv{0.0f};
  float multiplier = 0.0f;
  float mm_per_texel = 0.0f;
  glm::vec2 uv_per_unit{0.0f};
  glm::vec3 sum{0.0f};
  glm::vec3 weight{0.0f};
  glm::vec4 out{0.0f};
};

// main() of poisson_blur.frag for the covered texel (x, y), every variable and uniform held
// in `a`'s precision. `normalise_weights` models the suggested fix of dividing the weights by
// their per-channel sum on the CPU.
inline BlurModelTrace modelBlurTexel(const Arithmetic& a, const BlurModelInputs& in,
                                     const BlurPassKernel& kernel, int x, int y,
                                     bool normalise_weights = false) {
  BlurModelTrace t;
  const float texel_size = a(1.0f / in.size);
  // gl_FragCoord is highp in GLSL ES 3.00; the product lands in a variable of `a`'s precision.
  t.uv = a(glm::vec2(x + 0.5f, y + 0.5f) * texel_size);
  t.multiplier = a(a(in.kernel_encoded) * a(255.0f / 128.0f));
  t.mm_per_texel = a(std::exp2(a(a(a(in.stretch_encoded) * 20.0f) - 10.0f)));
  const float radius = a(a(kernel.radius_mm) * t.multiplier);
  t.uv_per_unit = glm::vec2(a(a(radius / t.mm_per_texel) * texel_size));
  glm::vec3 total(0.0f);
  for (const auto& w : kernel.weights) total += w;
  for (std::size_t i = 0; i < kernel.taps.size(); ++i) {
    const glm::vec3 w = a(normalise_weights ? kernel.weights[i] / total : kernel.weights[i]);
    const glm::vec2 tap_uv = a(t.uv + a(a(kernel.taps[i]) * t.uv_per_unit));
    const glm::vec4 s = a(sampleBilinear(in, tap_uv));
    t.sum = a(t.sum + a(w * glm::vec3(s)));
    t.weight = a(t.weight + a(w * s.a));
  }
  t.out = glm::vec4(a(t.sum / glm::max(t.weight, glm::vec3(a(1e-6f)))), 1.0f);
  return t;
}

// A covered light map of one constant colour (stored as fp16, as RGBA16F holds it).
inline std::vector<float> constantLightMap(int size, float value) {
  std::vector<float> v(static_cast<std::size_t>(size) * size * 4);
  const float stored = glm::unpackHalf1x16(glm::packHalf1x16(value));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = (i % 4 == 3) ? 1.0f : stored;
  return v;
}

}  // namespace skin::test
