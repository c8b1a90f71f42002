// Paper steps 1-2: diffuse irradiance into the light map, rasterized in texture space, the
// shadow caster dimmed by the shadow map.
#pragma once

#include "gl/program.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

class IrradiancePass {
 public:
  IrradiancePass();
  // Clears the light map to (0,0,0,0) = "no chart here", then shades every covered texel.
  void run(const RenderTarget& light_map, const std::vector<MeshDraw>& skin,
           const Lighting& lighting, float encode_scale) const;

 private:
  Program program_;
};

}  // namespace skin

namespace skin {
// Binds `target`, clears it to (0,0,0,0) and sets the state for a texture-space raster.
void beginTextureSpaceRaster(const RenderTarget& target);
}  // namespace skin
