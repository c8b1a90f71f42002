// Texture-space early-z culling (Gosselin et al.): clears the light maps' shared depth to 1,
// then writes depth 0 for the dilation ring and for every texel of skin facing the camera.
// Every later texture-space pass draws at depth 0 with depth test EQUAL, so the hardware's
// early-z skips the culled texels before their fragment shaders run.
#pragma once

#include <map>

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
  // One ring per size: setting a size again replaces that size's ring, the others stay (each
  // level of a view-sized light map has its own).
  void setDilationRing(const std::vector<RingSpan>& spans, int size);
  bool hasDilationRing(int size) const;
  // `target`: a light map whose depth attachment is the shared cull mask, written whole.
  // `with_ring`: also keep the dilation ring (when a blur dilates), the one set for the
  // target's width.
  void run(const RenderTarget& target, const std::vector<MeshDraw>& skin, bool with_ring,
           const glm::vec3& camera_position_head, float margin) const;
  // The mask over (0,0)..(size, size) of `target`'s depth (a level, or a view-sized base):
  // the ring set for `size`. The depth outside the viewport is left as it was, and no pass
  // drawn at this size reads it.
  void run(const RenderTarget& target, int size, const std::vector<MeshDraw>& skin, bool with_ring,
           const glm::vec3& camera_position_head, float margin) const;

 private:
  struct Ring {
    VertexArrayName vertex_array;
    BufferName vertices;
    GLsizei vertex_count = 0;
  };
  Program program_;
  Program ring_program_;
  std::map<int, Ring> rings_;  // by light-map size
};

}  // namespace skin
