// The built-in scene: a head-sized (~0.2 m tall) closed mesh with a nose and ears, generated
// in code so the renderer needs no asset files.
#pragma once

#include "scene/scene.hpp"

namespace skin {

struct DefaultHeadOptions {
  int grid = 48;  // quads per side of each of the six cube-face charts
  int albedo_size = 1024;
  int kernel_map_size = 256;
  bool hair_fringe = true;  // alpha cards over the forehead: translucent, tinted shadows
};

// Six charts (the faces of a cube projected onto the head) in a 3x2 atlas with gutters, so UV
// seams and dilation matter. Key light (shadow caster) from the upper left front, fill light
// from the right. Kernel-size map: 1x on the face, 2x on the ears (thin, translucent).
Scene makeDefaultHeadScene(const DefaultHeadOptions& options = {});

// The default head's lights, for scenes that bring none (loaded files without lights): a
// shadow-casting key from the upper left front and a dim, cool fill from the right, both
// given in world space for a camera on +Z.
std::vector<DirectionalLight> defaultLightRig();
// The default rig's ambient: a dim, slightly blue sky above and a warm, darker ground below.
AmbientLight defaultAmbientLight();

// The head's surface: distance from the centre along unit direction `d`, in metres.
float defaultHeadRadius(const glm::vec3& d);

// Where chart `face` (0..5: +X, -X, +Y, -Y, +Z, -Z) lies in the atlas: uv = origin + size * st.
struct ChartRect {
  glm::vec2 origin;
  float size;
};
ChartRect defaultHeadChart(int face);

}  // namespace skin
