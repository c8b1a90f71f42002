// The GPU's own shadow, for `reference --visibility gpu`: with it the reference and the GPU
// image share the shadow-casting light's visibility (shadow-map PCF included), so the difference
// between them is the scattering alone, not shadow map against ray cast.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace skin {

// The GPU's shadow of its shadow-casting light, read back, evaluated on the CPU the way
// shaders_es/lighting.glsl's shadowTransmittance() does.
struct ShadowVisibilityMap {
  int light = -1;                   // index into Scene::lights of the light this map shadows
  glm::dmat4 world_to_shadow{1.0};  // world position (m) -> shadow texture coordinates after
                                    // dividing by w: x, y in [0,1] (texel centres at (i+0.5)/size),
                                    // z the depth compared with the map, in [0,1]
  int size = 0;                     // square depth map, texels per side
  std::vector<float> depth;         // size*size, row-major, row 0 at y = 0 (GL order), as stored
                                    // (polygon offset included)
  int hair_size = 0;                // 0: no hair opacity map
  std::vector<float> hair_opacity_rgb;  // 3*hair_size*hair_size, RGB, row 0 at y = 0
  // The GPU looks its shadow up at position + unit normal * normal_offset_m (against acne;
  // texture_space.vert, final.vert); the reference does the same with its shading normal.
  double normal_offset_m = 0.0;
  // 1 outside [0,1]^3 (nothing known to occlude); else GL_LINEAR depth compare (GL_LEQUAL: ref
  // z <= stored depth is lit) of the 2x2 texels around the point, bilinearly weighted at texel
  // centres with CLAMP_TO_EDGE, times clamp(1 - bilinear(hair opacity), 0, 1) per channel.
  glm::dvec3 transmittance(const glm::dvec3& world_position) const;
};

// Throws std::invalid_argument naming what does not fit: a light index outside the scene's
// `light_count` lights, or depth / hair opacity sizes that disagree with size / hair_size.
void checkShadowVisibilityMap(const ShadowVisibilityMap& map, std::size_t light_count);

}  // namespace skin
