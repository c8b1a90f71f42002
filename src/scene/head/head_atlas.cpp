#include "scene/head/head_atlas.hpp"

#include <algorithm>
#include <cmath>

#include "scene/head/head_shape.hpp"

namespace skin {
namespace {

// 16-texel gutters at 1024 (4 at 256, the smallest preset's light map, as wide as the
// dilation ring), so a level downsampled 4x still keeps every chart apart.
constexpr float kGutter = 16.0f / 1024.0f;
// The face takes the top of the atlas; the back, the caps and the ears share a row below.
constexpr float kBottomRowHeight = 0.30f;
constexpr float kFaceHeight = 1.0f - 3.0f * kGutter - kBottomRowHeight;
constexpr float kBottomRowY = 2.0f * kGutter + kFaceHeight;
constexpr float kBackWidth = 0.36f;
constexpr float kCapWidth = 0.21f;
constexpr float kEarX = 4.0f * kGutter + kBackWidth + 2.0f * kCapWidth;
constexpr float kEarSize = 0.5f * (kBottomRowHeight - kGutter);

}  // namespace

ChartRect defaultHeadChart(HeadChart chart) {
  switch (chart) {
    case HeadChart::kFace:
      return {{kGutter, kGutter}, {1.0f - 2.0f * kGutter, kFaceHeight}};
    case HeadChart::kBack:
      return {{kGutter, kBottomRowY}, {kBackWidth, kBottomRowHeight}};
    case HeadChart::kCrown:
      return {{2.0f * kGutter + kBackWidth, kBottomRowY}, {kCapWidth, kBottomRowHeight}};
    case HeadChart::kNeck:
      return {{3.0f * kGutter + kBackWidth + kCapWidth, kBottomRowY},
              {kCapWidth, kBottomRowHeight}};
    case HeadChart::kRightEar:
      return {{kEarX, kBottomRowY}, {1.0f - kGutter - kEarX, kEarSize}};
    case HeadChart::kLeftEar:
    default:
      return {{kEarX, kBottomRowY + kEarSize + kGutter}, {1.0f - kGutter - kEarX, kEarSize}};
  }
}

namespace head {
namespace {

// The two faces of an ear: ellipses side by side in the chart, a gutter between them.
struct EarDisc {
  glm::vec2 centre;
  glm::vec2 radii;
};
EarDisc earDisc(HeadChart chart, int face) {
  const ChartRect r = defaultHeadChart(chart);
  const float half = 0.5f * (r.size.x - kGutter);
  EarDisc disc;
  disc.radii = {0.5f * half, 0.5f * r.size.y};
  disc.centre = {r.origin.x + (face > 0 ? 0.5f * half : r.size.x - 0.5f * half),
                 r.origin.y + 0.5f * r.size.y};
  return disc;
}

float distanceToRect(const glm::vec2& uv, const ChartRect& r) {
  const glm::vec2 clamped = glm::clamp(uv, r.origin, r.origin + r.size);
  return glm::length(uv - clamped);
}

float elevationOfCap(HeadChart chart, float rho) {
  return chart == HeadChart::kCrown ? kBandTop + (0.5f * kPi - kBandTop) * (1.0f - rho)
                                    : kBandBottom - (0.5f * kPi + kBandBottom) * (1.0f - rho);
}

}  // namespace

glm::vec2 bandUv(HeadChart chart, float azimuth_rad, float elevation_rad) {
  const ChartRect r = defaultHeadChart(chart);
  const float t = (elevation_rad - kBandBottom) / (kBandTop - kBandBottom);
  const float s = chart == HeadChart::kFace
                      ? (azimuth_rad + kFaceHalfAzimuth) / (2.0f * kFaceHalfAzimuth)
                      : (azimuth_rad - kFaceHalfAzimuth) / (2.0f * (kPi - kFaceHalfAzimuth));
  return r.origin + r.size * glm::vec2(s, t);
}

glm::vec2 capUv(HeadChart chart, float rho, float azimuth_rad) {
  const ChartRect r = defaultHeadChart(chart);
  return r.origin + 0.5f * r.size +
         0.5f * r.size * rho * glm::vec2(std::sin(azimuth_rad), std::cos(azimuth_rad));
}

glm::vec2 earUv(HeadChart chart, float rho, float alpha_rad, int face) {
  const EarDisc disc = earDisc(chart, face);
  return disc.centre + disc.radii * rho * glm::vec2(std::cos(alpha_rad), std::sin(alpha_rad));
}

SurfaceSample surfaceAt(const glm::vec2& uv) {
  SurfaceSample sample;
  float best = 1e9f;
  for (int c = 0; c < kHeadChartCount; ++c) {
    const float d = distanceToRect(uv, defaultHeadChart(static_cast<HeadChart>(c)));
    if (d < best) {
      best = d;
      sample.chart = static_cast<HeadChart>(c);
    }
  }
  const ChartRect r = defaultHeadChart(sample.chart);
  const glm::vec2 st = glm::clamp(r.st(uv), glm::vec2(0.0f), glm::vec2(1.0f));
  sample.on_chart = best == 0.0f;
  switch (sample.chart) {
    case HeadChart::kFace:
    case HeadChart::kBack: {
      const float elevation = kBandBottom + st.y * (kBandTop - kBandBottom);
      const float azimuth = sample.chart == HeadChart::kFace
                                ? -kFaceHalfAzimuth + st.x * 2.0f * kFaceHalfAzimuth
                                : kFaceHalfAzimuth + st.x * 2.0f * (kPi - kFaceHalfAzimuth);
      sample.direction = directionAt(azimuth, elevation);
      break;
    }
    case HeadChart::kCrown:
    case HeadChart::kNeck: {
      const glm::vec2 e = 2.0f * st - 1.0f;
      const float rho = std::min(glm::length(e), 1.0f);
      sample.on_chart = sample.on_chart && glm::length(e) <= 1.0f;
      sample.direction = directionAt(std::atan2(e.x, e.y), elevationOfCap(sample.chart, rho));
      break;
    }
    default: {
      sample.ear = true;
      sample.ear_side = sample.chart == HeadChart::kRightEar ? 1 : -1;
      const glm::vec2 centre = r.origin + 0.5f * r.size;
      const int face = uv.x < centre.x ? 1 : -1;
      const EarDisc disc = earDisc(sample.chart, face);
      const glm::vec2 e = (uv - disc.centre) / disc.radii;
      const float rho = std::min(glm::length(e), 1.0f);
      sample.on_chart = sample.on_chart && glm::length(e) <= 1.0f;
      sample.position = earPoint(sample.ear_side, rho, std::atan2(e.y, e.x), face);
      sample.direction = glm::normalize(sample.position);
      return sample;
    }
  }
  sample.position = sample.direction * baseRadius(sample.direction);
  return sample;
}

}  // namespace head
}  // namespace skin
