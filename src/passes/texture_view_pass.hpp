// Copies a texture into an 8-bit target so --dump-dir can write stages GLES cannot read
// back directly (depth textures).
#pragma once

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

class TextureViewPass {
 public:
  TextureViewPass();
  // Depth textures are sampled with comparison off for the copy and restored after.
  void run(const Texture2D& source, const RenderTarget& target, bool single_channel,
           bool is_depth_compare_texture) const;

 private:
  Program program_;
  VertexArrayName empty_vertex_array_;
};

}  // namespace skin
