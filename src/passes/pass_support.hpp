// What several passes share: the cull-mask depth state, the set-up of a texture-space raster and
// the uniforms every lit pass sets the same way. One unit, so passes never include each other.
#pragma once

#include "gl/program.hpp"
#include "gl/texture.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

// State for the passes after culling: depth test EQUAL 0, no depth writes.
void useCullMask(bool enabled);

// Binds `target`, clears its colour to (0,0,0,0) and sets the state for a texture-space raster
// (depth test EQUAL against the cull mask when `cull_mask`).
void beginTextureSpaceRaster(const RenderTarget& target, bool cull_mask);

void setLightingUniforms(const Program& program, const Lighting& lighting);
void setMeshUniforms(const Program& program, const MeshDraw& draw);

}  // namespace skin
