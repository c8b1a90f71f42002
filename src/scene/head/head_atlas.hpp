// The built-in head's atlas: where each chart's parameters land in UV, and the way back from
// a texel to the surface point it shows (for painting textures into the charts).
#pragma once

#include <glm/glm.hpp>

#include "scene/default_head.hpp"

namespace skin::head {

constexpr float kPi = 3.14159265358979f;
constexpr float kFaceHalfAzimuth = kFaceHalfAzimuthDeg * kPi / 180.0f;
constexpr float kBandTop = kBandTopDeg * kPi / 180.0f;
constexpr float kBandBottom = kBandBottomDeg * kPi / 180.0f;

// Band charts (kFace, kBack): UV of a direction's azimuth (kFace: in [-kFaceHalfAzimuth,
// kFaceHalfAzimuth]; kBack: in [kFaceHalfAzimuth, 2 pi - kFaceHalfAzimuth]) and elevation.
glm::vec2 bandUv(HeadChart chart, float azimuth_rad, float elevation_rad);
// Caps (kCrown, kNeck): rho = 0 at the pole, 1 on the band's edge.
glm::vec2 capUv(HeadChart chart, float rho, float azimuth_rad);
// Ear charts: the outer face (face = +1) on the left half of the chart, the inner on the right.
glm::vec2 earUv(HeadChart chart, float rho, float alpha_rad, int face);

// What a texel shows. Texels off every chart take the nearest chart's border, so textures are
// dilated into the gutters and filtering never mixes a gutter colour into a chart.
struct SurfaceSample {
  HeadChart chart = HeadChart::kFace;
  bool ear = false;
  int ear_side = 0;       // +1 right (+X), -1 left
  bool on_chart = false;  // the texel centre lies on the chart itself, not in a gutter
  glm::vec3 direction{0.0f, 0.0f, 1.0f};  // from the head's centre (skin charts)
  glm::vec3 position{0.0f};               // on the base skin, or on the ear flap
};
SurfaceSample surfaceAt(const glm::vec2& uv);

}  // namespace skin::head
