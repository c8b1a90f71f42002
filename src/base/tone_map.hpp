// The final pass's display transform (shaders_es/final.frag) on the CPU, once: the tone map and
// the sRGB transfer function. Float for images and GL clear colours, double for the reference
// renderer, both from the one formula below so they cannot drift apart.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace skin {
namespace tone_map_detail {

template <typename Real>
Real toneMap(Real linear) {
  static_assert(std::is_floating_point_v<Real>);
  const Real over = std::max(linear - Real(0.8), Real(0));
  return std::min(linear, Real(0.8)) + Real(0.2) * (Real(1) - std::exp(-over / Real(0.2)));
}

template <typename Real>
Real srgbEncode(Real linear) {
  static_assert(std::is_floating_point_v<Real>);
  const Real c = std::clamp(linear, Real(0), Real(1));
  return c <= Real(0.0031308) ? Real(12.92) * c
                              : Real(1.055) * std::pow(c, Real(1) / Real(2.4)) - Real(0.055);
}

template <typename Real>
Real srgbDecode(Real encoded) {
  static_assert(std::is_floating_point_v<Real>);
  return encoded <= Real(0.04045) ? encoded / Real(12.92)
                                  : std::pow((encoded + Real(0.055)) / Real(1.055), Real(2.4));
}

}  // namespace tone_map_detail

// Identity up to 0.8, then an exponential shoulder towards 1.
inline float toneMap(float linear) {
  return tone_map_detail::toneMap(linear);
}
inline double toneMap(double linear) {
  return tone_map_detail::toneMap(linear);
}

// Linear -> sRGB-encoded, clamped to [0, 1] first.
inline float srgbEncode(float linear) {
  return tone_map_detail::srgbEncode(linear);
}
inline double srgbEncode(double linear) {
  return tone_map_detail::srgbEncode(linear);
}

// sRGB-encoded -> linear.
inline float srgbDecode(float encoded) {
  return tone_map_detail::srgbDecode(encoded);
}
inline double srgbDecode(double encoded) {
  return tone_map_detail::srgbDecode(encoded);
}

}  // namespace skin
