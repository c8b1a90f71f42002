// Paper step 4: the mesh from the camera with the blurred light map as diffuse irradiance and
// a specular lobe per light (or, for the plain technique, direct Lambert).
#pragma once

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"
#include "render/render_settings.hpp"

namespace skin {

struct FinalInputs {
  const Texture2D* light_map = nullptr;  // texture-space technique only
  float light_map_decode = 1.0f;
  glm::vec3 camera_position_head{0.0f};
  glm::vec3 background{0.02f, 0.02f, 0.025f};  // linear
  float exposure = 1.0f;
};

class FinalPass {
 public:
  explicit FinalPass(Technique technique);
  // Clears `target` (colour + depth) and draws every object.
  void run(const RenderTarget& target, const std::vector<MeshDraw>& objects,
           const Lighting& lighting, const FinalInputs& inputs) const;

 private:
  Technique technique_;
  Program program_;
};

}  // namespace skin
