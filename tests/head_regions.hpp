// Which part of the built-in head a light-map texel shows, so tests can pick regions of the
// head (the face, behind an ear, the forehead) by where they are on the skin rather than by
// where the atlas happens to put them.
#pragma once

#include <cmath>

#include "scene/head/head_atlas.hpp"

namespace skin::test {

struct HeadTexel {
  bool on_skin = false;  // on a chart of the skull (not an ear, not a gutter)
  bool on_ear = false;
  float azimuth_deg = 0.0f;    // 0 = the face (+Z), +90 = the right ear (+X)
  float elevation_deg = 0.0f;  // 0 = level with the centre, +90 = the crown
};

inline HeadTexel headTexel(int x, int y, int size) {
  const head::SurfaceSample s = head::surfaceAt({(x + 0.5f) / size, (y + 0.5f) / size});
  HeadTexel t;
  t.on_skin = s.on_chart && !s.ear;
  t.on_ear = s.on_chart && s.ear;
  t.azimuth_deg = std::atan2(s.direction.x, s.direction.z) * 57.2957795f;
  t.elevation_deg = std::asin(std::fmax(-1.0f, std::fmin(1.0f, s.direction.y))) * 57.2957795f;
  return t;
}

}  // namespace skin::test
