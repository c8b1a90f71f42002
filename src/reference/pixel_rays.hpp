// Where each pixel centre's ray starts and points, as the final pass's camera sees it: the same
// perspective and look-at the renderer builds, in double precision; row 0 at the top. For
// measurements that map GPU pixels back onto analytic surfaces (the bench's slab edge, the
// selftest's sphere).
#pragma once

#include <cmath>
#include <optional>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/scene.hpp"

namespace skin {

class PixelRays {
 public:
  PixelRays(const Camera& camera, int width, int height) : width_(width), height_(height) {
    const glm::dmat4 view =
        glm::lookAt(glm::dvec3(camera.position), glm::dvec3(camera.target), glm::dvec3(camera.up));
    const glm::dmat4 projection =
        glm::perspective(glm::radians(static_cast<double>(camera.vertical_fov_deg)),
                         static_cast<double>(width) / height, static_cast<double>(camera.near_m),
                         static_cast<double>(camera.far_m));
    clip_to_world_ = glm::inverse(projection * view);
  }
  // The ray of pixel (x, row): from the near plane, unit direction.
  void ray(int x, int row, glm::dvec3* origin, glm::dvec3* direction) const {
    const double ndc_x = (x + 0.5) / width_ * 2.0 - 1.0;
    const double ndc_y = 1.0 - (row + 0.5) / height_ * 2.0;
    const glm::dvec4 n = clip_to_world_ * glm::dvec4(ndc_x, ndc_y, -1.0, 1.0);
    const glm::dvec4 f = clip_to_world_ * glm::dvec4(ndc_x, ndc_y, 1.0, 1.0);
    *origin = glm::dvec3(n) / n.w;
    *direction = glm::normalize(glm::dvec3(f) / f.w - *origin);
  }
  // The point on the plane through `point` with `normal` seen by pixel (x, row); nullopt when
  // the ray runs parallel to it or meets it behind the camera.
  std::optional<glm::dvec3> onPlane(int x, int row, const glm::dvec3& point,
                                    const glm::dvec3& normal) const {
    glm::dvec3 origin, direction;
    ray(x, row, &origin, &direction);
    const double denom = glm::dot(direction, normal);
    if (!(std::abs(denom) > 1e-300)) return std::nullopt;
    const double t = glm::dot(point - origin, normal) / denom;
    if (!(t > 0.0)) return std::nullopt;
    return origin + t * direction;
  }

 private:
  int width_, height_;
  glm::dmat4 clip_to_world_{1.0};
};

}  // namespace skin
