// A camera that orbits the head: what --camera-distance/--camera-orbit/--orbit-speed set, and
// what a kiosk's slow orbit animates.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.hpp"

namespace skin {

struct OrbitCamera {
  double distance_m = 0.6;     // from the head's centre
  double orbit_deg = 0.0;      // around the vertical axis; 0 looks at the face (+Z), 180 the back
  double elevation_deg = 0.0;  // above the head's centre
  bool look_away = false;      // the head is behind the camera
  float vertical_fov_deg = 28.0f;
};

// The camera for `orbit` around a head with this centre and radius. Near and far planes hug
// the head (near 1 mm..., far past the back of it) so depth precision follows the distance.
Camera orbitCameraAround(const glm::dvec3& center, double radius_m, const OrbitCamera& orbit);

// The orbit that reproduces `camera`'s position around `center` (for animating a scene's own
// camera).
OrbitCamera orbitOf(const Camera& camera, const glm::dvec3& center);

}  // namespace skin
