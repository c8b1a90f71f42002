// Translucent shadows (hybrid projective method): after the opaque casters are in the shadow
// map, hair is drawn into the same target with depth test on and depth writes off, adding its
// coloured opacity into the colour attachment. Receivers not in opaque shadow are attenuated by
// it (lighting.glsl, shadowTransmittance).
#pragma once

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

class HairShadowPass {
 public:
  HairShadowPass();
  void run(const DepthTarget& target, const std::vector<MeshDraw>& hair) const;

 private:
  Program program_;
};

}  // namespace skin
