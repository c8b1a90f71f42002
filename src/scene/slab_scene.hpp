// `builtin:slab`: a closed-form test scene for scattering at a shadow edge (issue 13, item 4).
//
// A flat, single-sided square slab of skin in the world's z = 0 plane, facing +Z, with one
// directional light tilted from +Z towards −X and a thin closed box high above the slab's −X
// half: the box's top edge on its +X side casts a straight hard shadow edge across the slab,
// along Y, through the slab's centre. Everything with x < 0 is in shadow, everything with x > 0
// is lit, over the whole slab; there is no ambient, so the irradiance steps from 0 to the full
// light. Across such an edge the scattered irradiance is the profile's edge response
// (reference/edge_response.hpp). The camera looks straight down −Z at the edge from 0.25 m and
// sees ±18 mm vertically (±30 mm across the edge at 800x480, 0.075 mm a pixel); the box stays
// outside its view for any aspect up to 3:1.
//
// Object [0], role skin: the slab, a regular grid of quads, all normals +Z, tangents +X, uv0
// mapping the square to [1/32, 31/32]² (u grows with x, v grows towards −y, so the light map
// reads like the view), so the light map has gutters. Constant grey albedo, no textures, no
// kernel-size map, the default roughness and specular.
// Object [1], role opaque: the occluder.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.hpp"

namespace skin {

struct SlabSceneOptions {
  double size_mm = 120.0;  // side of the square slab
  int grid = 64;           // quads per side
  float albedo = 0.8f;     // base colour factor, grey
  float specular_intensity = Material{}.specular_intensity;
  double light_tilt_deg = 40.0;      // between the light and the slab's normal, towards −X
  double occluder_height_mm = 50.0;  // of the box's underside above the slab
  double occluder_thickness_mm = 2.0;
};

Scene makeSlabScene(const SlabSceneOptions& options = {});

// What a measurement across the edge needs, computed from the scene's own float values (the
// light's direction and the box's corners as stored), so positions are exact to float rounding.
struct SlabEdgeGeometry {
  glm::dvec3 centre_m{0.0};  // the slab's centre, world
  glm::dvec3 normal{0.0};    // the slab's normal (+Z), towards the camera and the light
  glm::dvec3 across{0.0};  // unit, in the slab's plane, perpendicular to the edge, to the lit side
  glm::dvec3 along{0.0};   // unit, in the slab's plane, along the edge
  double size_mm = 0.0;    // the slab's side
  double edge_x_mm = 0.0;  // where the shadow edge lies along `across`, from the centre
  glm::dvec2 uv_min{0.0};  // uv0 of the slab's (−x, +y) corner, the square's inset in [0,1]²
  glm::dvec2 uv_max{0.0};  // uv0 of the (+x, −y) corner
  double lit_irradiance = 0.0;  // the light's intensity · N·L on the lit side (all channels)
};
SlabEdgeGeometry slabEdgeGeometry(const SlabSceneOptions& options = {});

// Signed distance across the edge in mm, positive on the lit side, of a world point (projected
// onto the slab's plane along its normal).
double slabAcrossEdgeMm(const SlabEdgeGeometry& geometry, const glm::dvec3& world_m);
// The same for a point of the slab given by its uv0 (a light-map texel's centre, say); uv
// outside [uv_min, uv_max] extrapolates the mapping.
double slabAcrossEdgeMmFromUv(const SlabEdgeGeometry& geometry, const glm::dvec2& uv0);

}  // namespace skin
