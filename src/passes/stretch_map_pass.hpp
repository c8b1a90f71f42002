// d'Eon's stretch map: millimetres of skin per light-map texel along u and v, so the blur's
// physical radius maps to the right number of texels on any unwrap. Geometry is static, so
// this runs once per light-map size, not every frame.
#pragma once

#include <cmath>

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

class StretchMapPass {
 public:
  StretchMapPass();
  void run(const RenderTarget& stretch_map, const std::vector<MeshDraw>& skin) const;
  // Into (0,0)..(size, size) of `stretch_map`: mm per texel of a `size` raster (pass `size` as
  // BlurInputs::stretch_size).
  void run(const RenderTarget& stretch_map, int size, const std::vector<MeshDraw>& skin) const;

 private:
  Program program_;
};

// Inverse of the shader's encoding (stretch_map.frag).
inline float decodeMmPerTexel(float encoded) {
  return std::exp2(encoded * 20.0f - 10.0f);
}

}  // namespace skin
