// Paper steps 1-2: diffuse irradiance into the light map, rasterized in texture space, the
// shadow caster dimmed by the shadow map.
#pragma once

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

class IrradiancePass {
 public:
  // `half_float_target`: the light map is RGBA16F (the shader then clamps and rounds).
  explicit IrradiancePass(bool half_float_target = false);
  // Clears the light map to (0,0,0,0) = "no chart here", then shades every covered texel
  // (with `cull_mask`, only those the cull pass kept).
  void run(const RenderTarget& light_map, const std::vector<MeshDraw>& skin,
           const Lighting& lighting, float encode_scale, bool cull_mask = false) const;
  // The same into (0,0)..(size, size) of `light_map` (the view-sized base, a viewport of an
  // allocation at the preset's largest size): light-map uv 0..1 lands on that square, so the
  // texels are 1/size apart. Only the viewport is cleared; the cull mask (if used) must have
  // been written at the same size.
  void run(const RenderTarget& light_map, int size, const std::vector<MeshDraw>& skin,
           const Lighting& lighting, float encode_scale, bool cull_mask = false) const;

 private:
  void draw(const std::vector<MeshDraw>& skin, const Lighting& lighting, float encode_scale,
            bool cull_mask) const;
  Program program_;
};

}  // namespace skin
