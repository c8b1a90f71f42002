// The small shaping functions the head's shape, textures and hair cards share, so the mesh
// and the paint agree on every edge and falloff.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace skin::head {

// Unnormalised Gaussian: 1 at x = 0.
inline float gaussian(float x, float sigma) {
  return std::exp(-0.5f * x * x / (sigma * sigma));
}

// GLSL's smoothstep, including e0 > e1 (a falling edge).
inline float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// [0, 1] to an 8-bit channel, rounded.
inline std::uint8_t toByte(float v) {
  return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

}  // namespace skin::head
