// Issue 14: the coarser levels of the light map (base/2, base/4, ...), each made from the one
// above it, so a blur stage can run at the coarsest level its width allows.
#pragma once

#include "gl/program.hpp"
#include "gl/texture.hpp"

namespace skin {

class DownsamplePass {
 public:
  // `half_float_target`: the levels are RGBA16F (the shader then rounds before storing).
  explicit DownsamplePass(bool half_float_target);
  // target(0..source_size/2) = coverage-weighted 2x2 average of source(0..source_size). The
  // light maps hold irradiance premultiplied by coverage (a), so the target holds
  //   a = the 2x2 mean coverage,  rgb = a * sum(a_i c_i) / sum(a_i)  (c_i = rgb_i / a_i),
  // i.e. rgb / a is the coverage-weighted mean colour: gutter texels (a = 0) add nothing, a
  // texel half on a chart keeps the chart's value, and a constant chart stays constant.
  // `source_size` is even and fits both allocations (used over a viewport of each). Read the
  // source before dilation: dilated texels carry a = 1 and would mix charts whose gutter is
  // narrower than 2^level texels.
  void run(const RenderTarget& source, int source_size, const RenderTarget& target) const;

 private:
  Program program_;
  VertexArrayName empty_vertex_array_;  // core profiles refuse draws with no VAO bound
};

}  // namespace skin
