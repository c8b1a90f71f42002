#include "reference/shadow_visibility.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skin {
namespace {

// The 2x2 texels GL_LINEAR reads at texture coordinate (x, y) of a size x size texture, with
// CLAMP_TO_EDGE, and their bilinear weights (texel centres at (i + 0.5) / size).
struct Footprint {
  int x[2], y[2];
  double ax, ay;  // weight of x[1], y[1]
};

Footprint footprint(double x, double y, int size) {
  const double fx = x * size - 0.5, fy = y * size - 0.5;
  const double x0 = std::floor(fx), y0 = std::floor(fy);
  const auto clamp = [size](double i) {
    return static_cast<int>(std::clamp(i, 0.0, static_cast<double>(size - 1)));
  };
  return {{clamp(x0), clamp(x0 + 1.0)}, {clamp(y0), clamp(y0 + 1.0)}, fx - x0, fy - y0};
}

}  // namespace

void checkShadowVisibilityMap(const ShadowVisibilityMap& map, std::size_t light_count) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("reference: gpu visibility map: " + what);
  };
  if (map.light < 0 || static_cast<std::size_t>(map.light) >= light_count) {
    fail("light " + std::to_string(map.light) + " is not one of the scene's " +
         std::to_string(light_count) + " lights");
  }
  if (map.size <= 0 || map.depth.size() != static_cast<std::size_t>(map.size) * map.size) {
    fail("depth has " + std::to_string(map.depth.size()) + " values for size " +
         std::to_string(map.size));
  }
  if (map.hair_size < 0 ||
      map.hair_opacity_rgb.size() != 3 * static_cast<std::size_t>(map.hair_size) * map.hair_size) {
    fail("hair opacity has " + std::to_string(map.hair_opacity_rgb.size()) +
         " values for hair size " + std::to_string(map.hair_size));
  }
  if (!std::isfinite(map.normal_offset_m)) fail("normal_offset_m is not finite");
}

glm::dvec3 ShadowVisibilityMap::transmittance(const glm::dvec3& world_position) const {
  const glm::dvec4 clip = world_to_shadow * glm::dvec4(world_position, 1.0);
  const glm::dvec3 coord = glm::dvec3(clip) / clip.w;
  for (int k = 0; k < 3; ++k) {
    // Not finite or outside the map: nothing known to occlude, as the shader treats it.
    if (!(coord[k] >= 0.0 && coord[k] <= 1.0)) return glm::dvec3(1.0);
  }
  if (size <= 0 || depth.size() != static_cast<std::size_t>(size) * size) return glm::dvec3(1.0);
  const Footprint d = footprint(coord.x, coord.y, size);
  double lit = 0.0;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      const double w = (i ? d.ax : 1.0 - d.ax) * (j ? d.ay : 1.0 - d.ay);
      const float stored = depth[static_cast<std::size_t>(d.y[j]) * size + d.x[i]];
      lit += w * (coord.z <= static_cast<double>(stored) ? 1.0 : 0.0);
    }
  }
  glm::dvec3 t(lit);
  if (hair_size > 0 &&
      hair_opacity_rgb.size() == 3 * static_cast<std::size_t>(hair_size) * hair_size) {
    const Footprint h = footprint(coord.x, coord.y, hair_size);
    glm::dvec3 opacity(0.0);
    for (int j = 0; j < 2; ++j) {
      for (int i = 0; i < 2; ++i) {
        const double w = (i ? h.ax : 1.0 - h.ax) * (j ? h.ay : 1.0 - h.ay);
        const std::size_t texel = static_cast<std::size_t>(h.y[j]) * hair_size + h.x[i];
        for (int c = 0; c < 3; ++c) opacity[c] += w * hair_opacity_rgb[3 * texel + c];
      }
    }
    t *= glm::clamp(glm::dvec3(1.0) - opacity, 0.0, 1.0);
  }
  return t;
}

}  // namespace skin
