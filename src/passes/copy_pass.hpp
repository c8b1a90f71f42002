// The fetch-rate yardstick (`skinrender bench`): one bilinear tap per texel from a light map
// into a target of the same size and format. A blur pass costs about its tap count times this
// on a GPU bound by texture fetches, so blur time / (taps × copy time) says how far the blur is
// from that limit (above 1: arithmetic or bandwidth beyond the fetches costs).
#pragma once

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

class CopyPass {
 public:
  // `half_float_target`: the target is RGBA16F (the shader then rounds as the blur does, so
  // both passes do the same work per stored texel).
  explicit CopyPass(bool half_float_target);
  // Reads `source` at each texel's centre through its sampler, writes `target` (same size).
  void run(const RenderTarget& source, const RenderTarget& target) const;

 private:
  Program program_;
  VertexArrayName empty_vertex_array_;  // core profiles refuse draws with no VAO bound
};

}  // namespace skin
