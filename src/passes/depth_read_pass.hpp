// Reads a shadow map's depth back (measurement only: the bench's accuracy measures evaluate the
// GPU's own shadow on the CPU). GLES 3 cannot glReadPixels a depth texture, so a full-screen
// pass packs each texel's 24-bit depth into an RGBA8 target that can be read.
#pragma once

#include <vector>

#include "gl/program.hpp"
#include "gl/texture.hpp"

namespace skin {

class DepthReadPass {
 public:
  DepthReadPass();
  // The depth of every texel of `shadow_map`, row 0 = GL's bottom row, in [0, 1] to 24 bits.
  // The shadow map's compare mode is switched off for the pass and restored after it.
  std::vector<float> read(const DepthTarget& shadow_map) const;
  // Its hair opacity attachment as linear RGB floats (3 per texel, row 0 = GL's bottom row);
  // empty when it has none.
  static std::vector<float> readHairOpacity(const DepthTarget& shadow_map);

 private:
  Program program_;
  VertexArrayName empty_vertex_array_;  // core profiles refuse draws with no VAO bound
};

}  // namespace skin
