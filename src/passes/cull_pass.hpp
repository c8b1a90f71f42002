// Texture-space early-z culling (Gosselin et al.): clears the light maps' shared depth to 1,
// then writes depth 0 for the dilation ring and for every texel of skin facing the camera.
// Every later texture-space pass draws at depth 0 with depth test EQUAL, so the hardware's
// early-z skips the culled texels before their fragment shaders run.
#pragma once

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

class CullPass {
 public:
  CullPass();
  // `target`: a light map whose depth attachment is the shared cull mask. `stretch_map`: its
  // blue channel marks the dilation ring (null when there is no blur).
  void run(const RenderTarget& target, const std::vector<MeshDraw>& skin,
           const Texture2D* stretch_map, const glm::vec3& camera_position_head, float margin) const;

 private:
  Program program_;
  Program gutter_program_;
  VertexArrayName empty_vertex_array_;
};

// State for the passes after culling: depth test EQUAL 0, no depth writes.
void useCullMask(bool enabled);

}  // namespace skin
