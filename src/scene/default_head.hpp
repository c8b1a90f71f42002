// The built-in scene: a head of adult proportions (about 0.23 m chin to crown) with a nose,
// lips, eye sockets with eyeballs, a jaw, a neck stump and thin ear flaps, generated in code
// so the renderer needs no asset files.
#pragma once

#include "scene/scene.hpp"

namespace skin {

struct DefaultHeadOptions {
  // Resolution: quads per 90 degrees of elevation on the head's band charts; every other
  // chart's grid follows from it, so the edge length is about even over the head.
  int grid = 80;
  int albedo_size = 1024;
  int kernel_map_size = 256;
  bool hair_fringe = true;  // alpha cards over the forehead: translucent, tinted shadows
  bool eyes = true;         // eyeballs (role opaque) in the sockets
};

// The skin's charts. The head is star-shaped about its centre: `kFace` covers azimuths within
// kFaceHalfAzimuthDeg of +Z and elevations [kBandBottomDeg, kBandTopDeg] (its seams run
// behind the ears, under the chin and along the hairline), `kBack` the rest of that band,
// `kCrown` and `kNeck` the caps above and below it (polar grids mapped to ellipses). Each ear
// is a thin flap with two charts (outer and inner side) in one rectangle.
enum class HeadChart { kFace, kBack, kCrown, kNeck, kRightEar, kLeftEar };
constexpr int kHeadChartCount = 6;
constexpr float kFaceHalfAzimuthDeg = 108.0f;
constexpr float kBandTopDeg = 48.0f;
constexpr float kBandBottomDeg = -58.0f;

// Where a chart lies in the atlas: uv = origin + size * st, st in [0,1]². On the band charts
// s grows with azimuth (on kFace from the left ear, -X, to the right ear, +X) and t with
// elevation (t = 1 at the top). On the caps and ears st is the chart's bounding rectangle.
struct ChartRect {
  glm::vec2 origin;
  glm::vec2 size;
  glm::vec2 st(const glm::vec2& uv) const { return (uv - origin) / size; }
};
ChartRect defaultHeadChart(HeadChart chart);

// Builds the scene: the head (one skin mesh: band, caps and ears), the eyes, the hair fringe,
// the default light rig with its ambient, and a camera on +Z.
Scene makeDefaultHeadScene(const DefaultHeadOptions& options = {});

// The default head's lights, for scenes that bring none (loaded files without lights): a
// shadow-casting key from the upper left front and a dim, cool fill from the right, both
// given in world space for a camera on +Z.
std::vector<DirectionalLight> defaultLightRig();
// The default rig's ambient: a dim, slightly blue sky above and a warm, darker ground below.
AmbientLight defaultAmbientLight();

// The head's skin (ears not included): distance from the centre along unit direction `d`, in
// metres.
float defaultHeadRadius(const glm::vec3& d);

// Landmarks of the head, in metres in its own frame (+Y up, +Z out of the face), for tests
// and for the camera scripts that frame a close-up.
struct HeadLandmarks {
  glm::vec3 nose_tip;
  glm::vec3 mouth_centre;
  glm::vec3 chin;
  glm::vec3 right_eye_centre;  // of the eyeball (+X side)
  float eyeball_radius_m;
  glm::vec3 right_ear_centre;  // middle of the flap (+X side)
  float ear_half_thickness_m;  // at the flap's thickest
};
HeadLandmarks defaultHeadLandmarks();

}  // namespace skin
