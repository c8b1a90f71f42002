#include "render/camera_rig.hpp"

#include <algorithm>
#include <cmath>

namespace skin {

Camera orbitCameraAround(const glm::dvec3& center, double radius_m, const OrbitCamera& orbit) {
  const double azimuth = glm::radians(orbit.orbit_deg);
  const double elevation = glm::radians(orbit.elevation_deg);
  const glm::dvec3 direction(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                             std::cos(azimuth) * std::cos(elevation));
  const double d = std::max(orbit.distance_m, 1e-6);
  const glm::dvec3 eye = center + direction * d;
  Camera camera;
  camera.position = glm::vec3(eye);
  camera.target = glm::vec3(orbit.look_away ? eye + direction : center);
  camera.up = std::abs(direction.y) > 0.999 ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
  camera.vertical_fov_deg = orbit.vertical_fov_deg;
  // Near at half the gap to the head (never below 1 mm, or 1/1000 of the distance inside it),
  // far just past its back.
  const double gap = d - radius_m;
  camera.near_m =
      static_cast<float>(gap > 0.0 ? std::max(0.5 * gap, 1e-3) : std::max(1e-3 * d, 1e-5));
  camera.far_m = static_cast<float>(d + 2.0 * radius_m);
  return camera;
}

OrbitCamera orbitOf(const Camera& camera, const glm::dvec3& center) {
  OrbitCamera orbit;
  const glm::dvec3 offset = glm::dvec3(camera.position) - center;
  orbit.distance_m = glm::length(offset);
  if (orbit.distance_m > 0.0) {
    const glm::dvec3 d = offset / orbit.distance_m;
    orbit.orbit_deg = glm::degrees(std::atan2(d.x, d.z));
    orbit.elevation_deg = glm::degrees(std::asin(std::clamp(d.y, -1.0, 1.0)));
  }
  orbit.vertical_fov_deg = camera.vertical_fov_deg;
  return orbit;
}

}  // namespace skin
