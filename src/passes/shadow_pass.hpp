// Paper step 2: the shadow map of the shadow-casting light (depth of every opaque caster).
#pragma once

#include <vector>

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"
#include "scene/scene.hpp"

namespace skin {

// An orthographic light frustum around the head's bounding sphere, for a directional light.
struct ShadowProjection {
  glm::dmat4 head_to_light_clip{1.0};
  glm::dmat4 head_to_shadow{1.0};  // clip -> [0,1] texture space
  double texel_m = 0.0;            // world size of one shadow texel
};
ShadowProjection fitShadowProjection(const glm::vec3& direction_to_light, double radius_m,
                                     int shadow_map_size);

class ShadowPass {
 public:
  ShadowPass();
  void run(const DepthTarget& target, const std::vector<MeshDraw>& casters) const;

 private:
  Program program_;
};

}  // namespace skin
