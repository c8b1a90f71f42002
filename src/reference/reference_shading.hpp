// The final pass's shading terms (shaders_es/final.frag) in double precision, so the reference
// differs from the GPU image only in how light diffuses under the skin. Its tone map and sRGB
// encoding are base/tone_map.hpp's, shared with every other CPU image.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

namespace skin::reference_shading {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSkinF0 = 0.028;  // Fresnel reflectance of skin at normal incidence

inline double beckmann(double n_dot_h, double m) {
  const double c2 = n_dot_h * n_dot_h;
  const double m2 = m * m;
  return std::exp((c2 - 1.0) / (c2 * m2)) / (kPi * m2 * c2 * c2);
}

// Kelemen/Szirmay-Kalos specular BRDF times N·L (GPU Gems 3, ch. 14), Schlick Fresnel with
// F0 = 0.028; h = l + v unnormalised, as final.frag has it.
inline double kelemenSzirmayKalos(const glm::dvec3& n, const glm::dvec3& l, const glm::dvec3& v,
                                  double m, double rho_s) {
  const double n_dot_l = glm::dot(n, l);
  if (!(n_dot_l > 0.0)) return 0.0;
  const glm::dvec3 h = l + v;
  const double hh = glm::dot(h, h);
  if (!(hh > 1e-12)) return 0.0;
  const glm::dvec3 h_unit = h / std::sqrt(hh);
  const double n_dot_h = glm::dot(n, h_unit);
  if (!(n_dot_h > 1e-4)) return 0.0;
  const double base = 1.0 - std::max(glm::dot(v, h_unit), 0.0);
  const double fresnel = kSkinF0 + (1.0 - kSkinF0) * std::pow(base, 5.0);
  return n_dot_l * rho_s * std::max(beckmann(n_dot_h, m) * fresnel / hh, 0.0);
}

// What an RGBA8 render target stores for a value in [0, 1].
inline unsigned char toUnorm8(double c) {
  return static_cast<unsigned char>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

}  // namespace skin::reference_shading
