#include "scene/head/head_shape.hpp"

#include <algorithm>
#include <cmath>

#include "scene/head/head_math.hpp"

namespace skin::head {
namespace {

// Adult proportions (metres): chin to crown ~0.23, ear to ear ~0.15, back to brow ~0.19.
struct Ellipsoid {
  glm::vec3 centre;
  glm::vec3 half;
};
constexpr Ellipsoid kCranium{{0.0f, 0.018f, -0.012f}, {0.075f, 0.097f, 0.098f}};
constexpr Ellipsoid kJaw{{0.0f, -0.046f, 0.008f}, {0.063f, 0.070f, 0.080f}};
// The neck: a round column whose end is nearly flat (a superquadric, |y|^6), cut below the
// frame of a portrait camera.
constexpr Ellipsoid kNeck{{0.0f, -0.080f, -0.020f}, {0.052f, 0.105f, 0.054f}};
// How far the smooth unions blend (metres): the jaw line and the fillet under the chin.
constexpr float kJawBlend = 0.010f;
constexpr float kNeckBlend = 0.022f;

// Landmarks the features are placed around (x, y of the base skin, metres).
constexpr float kEyeX = 0.032f;
constexpr float kEyeY = 0.0045f;
constexpr float kEyeballRadius = 0.012f;
// How far the cornea sits behind the skin the lids would make without a socket.
constexpr float kEyeSetBack = 0.0060f;
// The lid opening, as half-axes of the ellipse the lid margin follows.
constexpr float kLidHalfWidth = 0.0135f;
constexpr float kLidHalfHeight = 0.0062f;

// Ear flap: half height and half width of its outline, half thickness, flare away from the
// head, and where its front edge is rooted.
constexpr float kEarHalfHeight = 0.031f;
constexpr float kEarHalfWidth = 0.0165f;
constexpr float kEarHalfThickness = 0.0014f;
constexpr float kEarRimBulge = 0.0016f;
constexpr float kEarFlareRad = 0.38f;  // ~22 degrees: the back edge stands ~12 mm off the head
constexpr float kEarLeanBack = 0.25f;  // slope of the flap's long axis, back per up
constexpr float kEarCupping = 0.005f;  // the rim stands this much further out than the middle

float bump(float u, float v, float cu, float cv, float su, float sv) {
  return gaussian(u - cu, su) * gaussian(v - cv, sv);
}
// Polynomial smooth maximum (Quilez): equals max(a, b) where they differ by more than k.
float smoothMax(float a, float b, float k) {
  const float h = std::clamp(0.5f + 0.5f * (a - b) / k, 0.0f, 1.0f);
  return b + (a - b) * h + k * h * (1.0f - h);
}

// Where the ray from the origin along unit `d` leaves an ellipsoid that contains the origin.
float exitDistance(const Ellipsoid& e, const glm::vec3& d) {
  const glm::vec3 dd = d / e.half;
  const glm::vec3 cc = e.centre / e.half;
  const float a = glm::dot(dd, dd);
  const float b = -2.0f * glm::dot(dd, cc);
  const float c = glm::dot(cc, cc) - 1.0f;  // < 0: the origin is inside
  return (-b + std::sqrt(b * b - 4.0f * a * c)) / (2.0f * a);
}

// Where the ray from the origin along unit `d` leaves the neck column: the level set is convex
// and holds the origin, so the inside test changes once along the ray; bisection finds it.
float neckExitDistance(const glm::vec3& d) {
  auto inside = [&d](float t) {
    const glm::vec3 q = (t * d - kNeck.centre) / kNeck.half;
    const float y2 = q.y * q.y;
    return q.x * q.x + q.z * q.z + y2 * y2 * y2 < 1.0f;
  };
  float lo = 0.0f;
  float hi = 0.4f;  // beyond any point of the column
  for (int i = 0; i < 26; ++i) {
    const float mid = 0.5f * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return 0.5f * (lo + hi);
}

// A ridge along v = centre_v + bend * (u / half_width)^2, fading out past half_width.
float lipRidge(float u, float v, float centre_v, float bend, float sigma_v, float half_width) {
  const float q = u / half_width;
  return gaussian(v - (centre_v + bend * q * q), sigma_v) * std::exp(-0.5f * q * q * q * q);
}

float noseHeight(float u, float v) {
  // Dorsum from the nasion (v = 16 mm) to the tip (v = -34 mm), an S-curve: the bridge dips
  // at the nasion and rounds over at the tip; then the underside falls to the lip.
  const float along = smoothstep(0.016f, -0.034f, v);
  const float underside = 1.0f - smoothstep(-0.030f, -0.050f, v);
  const float half_width = 0.0050f + 0.0040f * smoothstep(0.010f, -0.035f, v);
  float h = 0.031f * along * underside * gaussian(u, half_width);
  h += 0.0035f * bump(u, v, 0.0f, -0.034f, 0.0060f, 0.0060f);                // tip
  h += 0.0080f * bump(std::abs(u), v, 0.0140f, -0.043f, 0.0048f, 0.0045f);   // alae
  h -= 0.0045f * bump(std::abs(u), v, 0.0068f, -0.0475f, 0.0026f, 0.0020f);  // nostrils
  return h;
}

float mouthHeight(float u, float v) {
  float h = 0.005f * bump(u, v, 0.0f, -0.062f, 0.022f, 0.016f);       // the teeth's arch
  h += 0.0024f * lipRidge(u, v, -0.0650f, 0.004f, 0.0030f, 0.0175f);  // upper lip
  h += 0.0028f * lipRidge(u, v, -0.0770f, 0.003f, 0.0034f, 0.0165f);  // lower lip
  h -= 0.0016f * lipRidge(u, v, -0.0710f, 0.004f, 0.0017f, 0.019f);   // the mouth's line
  h += 0.0100f * bump(u, v, 0.0f, -0.104f, 0.015f, 0.011f);           // chin
  h -= 0.0020f * bump(u, v, 0.0f, -0.089f, 0.012f, 0.003f);           // under the lower lip
  return h;
}

float eyeHeight(float u, float v) {
  const float du = (std::abs(u) - kEyeX) / kLidHalfWidth;
  const float dv = (v - kEyeY) / kLidHalfHeight;
  const float rho = std::sqrt(du * du + dv * dv);
  // The socket is open only inside the lid margin (rho < ~0.88), so the eyeball, set back
  // behind the skin, shows through an almond-shaped opening and nowhere else; the lids are a
  // fold standing a little proud around it.
  const float opening = 0.016f * (1.0f - smoothstep(0.75f, 1.0f, rho));
  const float lids = 0.0025f * gaussian(rho - 1.05f, 0.18f);
  return lids - opening;
}

float faceHeight(const FaceCoordinates& f, bool with_eyes) {
  if (f.front <= 0.0f) return 0.0f;
  const float au = std::abs(f.u);
  float h = noseHeight(f.u, f.v) + mouthHeight(f.u, f.v);
  h += 0.0040f * bump(au, f.v, 0.030f, 0.024f, 0.020f, 0.007f);   // brow ridge
  h += 0.0060f * bump(au, f.v, 0.048f, -0.018f, 0.015f, 0.012f);  // cheekbones
  if (with_eyes) h += eyeHeight(f.u, f.v);
  return f.front * h;
}

// The ear's frame: long axis (leaning back), across (flared out), outward normal.
struct EarFrame {
  glm::vec3 root;
  glm::vec3 up;
  glm::vec3 back;
  glm::vec3 out;
};
EarFrame makeEarFrame(int side) {
  const float s = side > 0 ? 1.0f : -1.0f;
  EarFrame frame;
  frame.up = glm::normalize(glm::vec3(0.0f, 1.0f, -kEarLeanBack));
  glm::vec3 back(s * std::sin(kEarFlareRad), 0.0f, -std::cos(kEarFlareRad));
  back = glm::normalize(back - frame.up * glm::dot(back, frame.up));
  frame.back = back;
  frame.out = glm::normalize(glm::cross(frame.up, frame.back));
  if (frame.out.x * s < 0.0f) frame.out = -frame.out;
  // Rooted 2 mm inside the side of the head, just behind the jaw's hinge.
  const glm::vec3 root_direction = glm::normalize(glm::vec3(s, -0.05f, -0.06f));
  frame.root = root_direction * (baseRadius(root_direction) - 0.002f);
  return frame;
}

// The frames are constants of the shape (the root sits on baseRadius): built once, not for
// every flap vertex and ear texel.
const EarFrame& earFrame(int side) {
  static const EarFrame kRight = makeEarFrame(1);
  static const EarFrame kLeft = makeEarFrame(-1);
  return side > 0 ? kRight : kLeft;
}

}  // namespace

glm::vec3 directionAt(float azimuth_rad, float elevation_rad) {
  const float c = std::cos(elevation_rad);
  return {c * std::sin(azimuth_rad), std::sin(elevation_rad), c * std::cos(azimuth_rad)};
}

// Where the ray leaves the neck's bounding box (slabs): the column lies inside it, so the
// column's exit is no further.
float neckBoxExit(const glm::vec3& d) {
  float t = 1e9f;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(d[axis]) < 1e-9f) continue;
    const float face = kNeck.centre[axis] + (d[axis] > 0.0f ? kNeck.half[axis] : -kNeck.half[axis]);
    t = std::min(t, face / d[axis]);
  }
  return t;
}

float baseRadius(const glm::vec3& d) {
  const float skull = smoothMax(exitDistance(kCranium, d), exitDistance(kJaw, d), kJawBlend);
  // Beyond the blend, smoothMax is the skull alone: skip the bisection where even the box
  // around the neck ends that far inside (most directions).
  if (neckBoxExit(d) < skull - kNeckBlend) return skull;
  return smoothMax(skull, neckExitDistance(d), kNeckBlend);
}

FaceCoordinates faceCoordinates(const glm::vec3& d) {
  return faceCoordinates(d, baseRadius(d));
}

FaceCoordinates faceCoordinates(const glm::vec3& d, float base_radius) {
  FaceCoordinates f;
  const glm::vec3 p = d * base_radius;
  f.u = p.x;
  f.v = p.y;
  f.front = smoothstep(0.30f, 0.65f, d.z);
  return f;
}

float skinRadius(const glm::vec3& d, bool with_eyes) {
  const float base = baseRadius(d);
  return base + faceHeight(faceCoordinates(d, base), with_eyes);
}

glm::vec3 skinPoint(const glm::vec3& d) {
  return d * skinRadius(d);
}

glm::vec3 skinNormal(const glm::vec3& d) {
  const glm::vec3 helper = std::abs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 t1 = glm::normalize(glm::cross(helper, d));
  const glm::vec3 t2 = glm::cross(d, t1);
  const float eps = 5e-4f;
  const glm::vec3 du =
      skinPoint(glm::normalize(d + eps * t1)) - skinPoint(glm::normalize(d - eps * t1));
  const glm::vec3 dv =
      skinPoint(glm::normalize(d + eps * t2)) - skinPoint(glm::normalize(d - eps * t2));
  glm::vec3 n = glm::normalize(glm::cross(du, dv));
  if (glm::dot(n, d) < 0.0f) n = -n;
  return n;
}

float lipWeight(const FaceCoordinates& f) {
  const float upper = lipRidge(f.u, f.v, -0.0655f, 0.004f, 0.0034f, 0.0175f);
  const float lower = lipRidge(f.u, f.v, -0.0770f, 0.003f, 0.0040f, 0.0165f);
  return f.front * std::min(1.0f, upper + lower);
}

float eyeRingParameter(const FaceCoordinates& f) {
  const float du = (std::abs(f.u) - kEyeX) / kLidHalfWidth;
  const float dv = (f.v - kEyeY) / kLidHalfHeight;
  return std::sqrt(du * du + dv * dv);
}

glm::vec3 earPoint(int side, float rho, float alpha_rad, int face) {
  const EarFrame& frame = earFrame(side);
  rho = std::clamp(rho, 0.0f, 1.0f);
  const float ca = std::cos(alpha_rad);
  const float sa = std::sin(alpha_rad);
  // Outline: wider at the top (the helix), narrower at the lobe.
  const float half_width = kEarHalfWidth * (1.0f + 0.18f * sa);
  const float along = kEarHalfHeight * rho * sa;
  const float across = kEarHalfWidth + half_width * rho * ca;  // 0 at the root edge
  // Thickness: thin in the middle, a rolled rim (the helix), closing at rho = 1.
  const float envelope = std::sqrt(std::max(0.0f, 1.0f - rho * rho));
  const float half_thickness =
      (kEarHalfThickness + kEarRimBulge * gaussian(rho - 0.86f, 0.06f)) * envelope;
  // Cupped: the rim stands out further than the middle; the concha is a bowl behind the canal.
  const float concha = 0.003f * bump(along, across, -0.004f, 0.8f * kEarHalfWidth, 0.009f, 0.007f);
  const float offset = kEarCupping * rho * rho - concha;
  return frame.root + along * frame.up + across * frame.back +
         (offset + static_cast<float>(face) * half_thickness) * frame.out;
}

glm::vec3 earOutward(int side) {
  return earFrame(side).out;
}

glm::vec3 earCentre(int side) {
  return earPoint(side, 0.0f, 0.0f, 1) - kEarHalfThickness * earFrame(side).out;
}

float earHalfThicknessMax() {
  // The rim's peak, where the bulge adds to the sheet (envelope at rho = 0.86 ~ 0.51).
  float best = 0.0f;
  for (int i = 0; i <= 100; ++i) {
    const float rho = i / 100.0f;
    best = std::max(best, (kEarHalfThickness + kEarRimBulge * gaussian(rho - 0.86f, 0.06f)) *
                              std::sqrt(std::max(0.0f, 1.0f - rho * rho)));
  }
  return best;
}

Eye eyeball(int side) {
  const float s = side > 0 ? 1.0f : -1.0f;
  // Against the skin without its socket: the cornea's front sits 1 mm behind where the skin
  // would be, so the lids close over its edge and the socket's floor lies behind it.
  const glm::vec3 toward = glm::normalize(glm::vec3(s * kEyeX, kEyeY, 0.085f));
  const glm::vec3 skin = toward * skinRadius(toward, false);
  Eye eye;
  eye.radius_m = kEyeballRadius;
  eye.centre = {s * kEyeX, kEyeY, skin.z - kEyeSetBack - kEyeballRadius};
  return eye;
}

}  // namespace skin::head
