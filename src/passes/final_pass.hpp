// Paper step 4: the mesh from the camera with the blurred light map as diffuse irradiance and
// a specular lobe per light (or, for the plain technique, direct Lambert).
#pragma once

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

struct FinalInputs {
  const Texture2D* light_map = nullptr;  // for the draws with use_light_map
  float light_map_decode = 1.0f;
  glm::vec3 camera_position_head{0.0f};
  glm::vec3 background{0.02f, 0.02f, 0.025f};  // linear
  float exposure = 1.0f;
  // Pre-integrated skin (technique preintegrated): skin draws look their diffuse up here by
  // (N.L, curvature in 1/mm over [min, max]).
  const Texture2D* preintegrated_lut = nullptr;
  glm::vec2 lut_curvature_range_per_mm{0.0f, 1.0f};
  bool diffuse_only = false;  // no specular (measurement: the diffuse model alone)
  // The linear colour, neither tone mapped nor sRGB-encoded, for a float target (measurement);
  // the background is then cleared to its linear value too.
  bool linear_output = false;
};

class FinalPass {
 public:
  FinalPass();
  // Clears `target` (colour + depth) and draws every object: opaque ones first, then hair,
  // alpha-blended without depth writes.
  void run(const RenderTarget& target, const std::vector<MeshDraw>& objects,
           const Lighting& lighting, const FinalInputs& inputs) const;

 private:
  void draw(const MeshDraw& draw) const;
  Program program_;
  mutable bool preintegrated_ = false;  // set per run()
};

}  // namespace skin
