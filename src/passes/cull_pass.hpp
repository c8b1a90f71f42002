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
  // The dilation ring (gutter texels the first blur pass dilates into), as runs of texels per
  // row of a `size`-texel light map: x0..x1 inclusive on row y. Static per light map: drawn
  // as quads, it costs a few thousand thin triangles instead of a full-screen pass.
  struct RingSpan {
    int y, x0, x1;
  };
  void setDilationRing(const std::vector<RingSpan>& spans, int size);
  // `target`: a light map whose depth attachment is the shared cull mask. `with_ring`: also
  // keep the dilation ring (when a blur dilates).
  void run(const RenderTarget& target, const std::vector<MeshDraw>& skin, bool with_ring,
           const glm::vec3& camera_position_head, float margin) const;

 private:
  Program program_;
  Program ring_program_;
  VertexArrayName ring_vertex_array_;
  BufferName ring_vertices_;
  GLsizei ring_vertex_count_ = 0;
};

}  // namespace skin
