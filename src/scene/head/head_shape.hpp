// The built-in head's shape, as closed-form functions: the skin over the skull is star-shaped
// about the origin (a radius per direction), the ears are thin flaps given by a disc
// parameter, the eyes are spheres. The mesh builder, the texture painter and the tests all
// evaluate these same functions, so seams, textures and geometry agree exactly.
#pragma once

#include <glm/glm.hpp>

namespace skin::head {

// Direction of azimuth `azimuth_rad` (0 = +Z, +90 deg = +X) and elevation `elevation_rad`.
glm::vec3 directionAt(float azimuth_rad, float elevation_rad);

// The skull's skin without the face's features: a smooth union of cranium, jaw and neck
// ellipsoids, each containing the origin, so every ray from it leaves the union once.
float baseRadius(const glm::vec3& d);
// With the face: nose, lips, chin, brow ridge, cheekbones; eye sockets and lids when
// `with_eyes` (the eyeballs are placed against the skin without them).
float skinRadius(const glm::vec3& d, bool with_eyes = true);
glm::vec3 skinPoint(const glm::vec3& d);
// Outward unit normal by central differences of skinPoint on the sphere of directions, so
// vertices duplicated along seams get identical normals.
glm::vec3 skinNormal(const glm::vec3& d);

// How much of a face feature a point of the base skin is (0..1 weights), for the painter:
// `u`, `v` are the base point's x and y in metres, `front` gates the face to +Z.
struct FaceCoordinates {
  float u = 0.0f;
  float v = 0.0f;
  float front = 0.0f;
};
FaceCoordinates faceCoordinates(const glm::vec3& d);
// The same, given baseRadius(d).
FaceCoordinates faceCoordinates(const glm::vec3& d, float base_radius);
float lipWeight(const FaceCoordinates& f);
// Lid parameter of the (right, +X, when u > 0) eye: 1 on the lid margin, 0 at the eye centre.
float eyeRingParameter(const FaceCoordinates& f);

// Ears. side = +1: the right ear (+X), -1: the left. A flap point is given by the disc
// parameter (rho in [0,1], alpha around the outline) and which face of the flap (face = +1
// outer, -1 inner, the two meet on the rim at rho = 1).
glm::vec3 earPoint(int side, float rho, float alpha_rad, int face);
glm::vec3 earOutward(int side);  // the flap's outer-face normal before cupping
glm::vec3 earCentre(int side);
float earHalfThicknessMax();

struct Eye {
  glm::vec3 centre;
  float radius_m;
};
Eye eyeball(int side);

}  // namespace skin::head
