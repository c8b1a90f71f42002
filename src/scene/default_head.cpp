#include "scene/default_head.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "base/tone_map.hpp"
#include "scene/head/head_atlas.hpp"
#include "scene/head/head_math.hpp"
#include "scene/head/head_shape.hpp"
#include "scene/head/head_textures.hpp"
#include "scene/mesh_tools.hpp"

namespace skin {
namespace {

using head::kBandBottom;
using head::kBandTop;
using head::kFaceHalfAzimuth;
using head::kPi;
using head::smoothstep;
using head::toByte;

// The band's grid is densest at the middle of the face (between the nose tip and the mouth),
// where it is 0.45 of the uniform spacing.
constexpr float kFaceCentreElevation = -0.35f;
constexpr float kFaceWarp = 0.55f;

// Evenly spaced values from a to b, both ends exact (so shared chart borders get bit-identical
// parameters, hence bit-identical positions and normals: the mesh is closed).
std::vector<float> spaced(float a, float b, int intervals) {
  std::vector<float> values(static_cast<std::size_t>(intervals) + 1);
  for (int i = 0; i <= intervals; ++i) values[i] = a + (b - a) * i / intervals;
  values.front() = a;
  values.back() = b;
  return values;
}

// Like spaced(), but denser around `centre` (in [a, b]): each side runs centre + (end - centre) *
// ((1 - c) t + c t^3) for uniform t, so the spacing at the centre is (1 - c) of the uniform one
// and grows towards the ends. The face's features (nose, lids, lips) are curved on a scale of
// millimetres; the sides of the head are not.
std::vector<float> spacedDenserAt(float a, float b, float centre, float c, int intervals) {
  const int below = std::clamp(static_cast<int>(std::lround(intervals * (centre - a) / (b - a))), 1,
                               intervals - 1);
  std::vector<float> values;
  values.reserve(static_cast<std::size_t>(intervals) + 1);
  for (int i = below; i >= 1; --i) {
    const float t = static_cast<float>(i) / below;
    values.push_back(centre + (a - centre) * ((1.0f - c) * t + c * t * t * t));
  }
  for (int i = 0; i <= intervals - below; ++i) {
    const float t = static_cast<float>(i) / (intervals - below);
    values.push_back(centre + (b - centre) * ((1.0f - c) * t + c * t * t * t));
  }
  values.front() = a;
  values.back() = b;
  return values;
}

void addQuad(Mesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
}

// The head's grid resolution, derived from DefaultHeadOptions::grid (quads per 90 degrees of
// elevation) so that quads are about square on the skin.
struct HeadGrid {
  std::vector<float> azimuths;  // around the band: the face's columns, then the back's
  int face_columns = 0;
  std::vector<float> elevations;  // the band's rows, bottom to top
  int crown_rings = 0;
  int neck_rings = 0;
  int ear_rings = 0;
  int ear_segments = 0;
};
HeadGrid headGrid(int grid) {
  HeadGrid g;
  const float per_radian = grid / (0.5f * kPi);
  const int rows =
      std::max(2, static_cast<int>(std::lround((kBandTop - kBandBottom) * per_radian)));
  // The band's circumference at ear level is about 0.8 of the meridian's arc per radian.
  const int face_columns =
      std::max(2, static_cast<int>(std::lround(2.0f * kFaceHalfAzimuth * per_radian * 0.8f)));
  const int back_columns = std::max(
      2, static_cast<int>(std::lround(2.0f * (kPi - kFaceHalfAzimuth) * per_radian * 0.8f)));
  g.elevations = spacedDenserAt(kBandBottom, kBandTop, kFaceCentreElevation, kFaceWarp, rows);
  g.face_columns = face_columns;
  g.azimuths = spacedDenserAt(-kFaceHalfAzimuth, kFaceHalfAzimuth, 0.0f, kFaceWarp, face_columns);
  const std::vector<float> back =
      spaced(kFaceHalfAzimuth, 2.0f * kPi - kFaceHalfAzimuth, back_columns);
  g.azimuths.insert(g.azimuths.end(), back.begin() + 1, back.end() - 1);  // the ring closes
  g.crown_rings = std::max(2, static_cast<int>(std::lround((0.5f * kPi - kBandTop) * per_radian)));
  // The neck's sides run nearly along the rays from the centre: more rings per radian.
  g.neck_rings =
      std::max(2, static_cast<int>(std::lround((0.5f * kPi + kBandBottom) * per_radian * 1.5f)));
  g.ear_rings = std::max(2, grid / 5);
  g.ear_segments = std::max(8, grid * 3 / 5);
  return g;
}

std::uint32_t addSkinVertex(Mesh& mesh, const glm::vec3& d, const glm::vec2& uv) {
  mesh.positions.push_back(head::skinPoint(d));
  mesh.normals.push_back(head::skinNormal(d));
  mesh.uv0.push_back(uv);
  return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

void addBand(Mesh& mesh, const HeadGrid& g, HeadChart chart) {
  const int ring = static_cast<int>(g.azimuths.size());
  const int first = chart == HeadChart::kFace ? 0 : g.face_columns;
  const int columns = chart == HeadChart::kFace ? g.face_columns : ring - g.face_columns;
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  const int rows = static_cast<int>(g.elevations.size()) - 1;
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= columns; ++i) {
      const float azimuth = g.azimuths[(first + i) % ring];
      // The UV runs on past 2 pi for the back's last column, whose position is the face's first.
      const float uv_azimuth = first + i == ring ? 2.0f * kPi - kFaceHalfAzimuth : azimuth;
      addSkinVertex(mesh, head::directionAt(azimuth, g.elevations[j]),
                    head::bandUv(chart, uv_azimuth, g.elevations[j]));
    }
  }
  const auto stride = static_cast<std::uint32_t>(columns + 1);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const std::uint32_t a = base + j * stride + i;
      addQuad(mesh, a, a + 1, a + 1 + stride, a + stride);
    }
  }
}

// A polar grid: one centre vertex, then `rings` rings; the last ring is the chart's border.
// Ring k uses every stride(k)-th of `segments` angles (a power of two dividing `segments`, at
// most halving from one ring to the next), so rings near the centre are not crowded.
// `vertex(rho, angle index, is centre)` appends a vertex and returns it.
void addPolarGrid(Mesh& mesh, int rings, std::size_t segments,
                  const std::function<std::size_t(int)>& stride,
                  const std::function<std::uint32_t(float, std::size_t, bool)>& vertex) {
  const std::uint32_t centre = vertex(0.0f, 0, true);
  std::vector<std::uint32_t> previous;  // indexed by angle index / previous stride
  std::size_t previous_stride = 0;
  for (int k = 1; k <= rings; ++k) {
    const float rho = k == rings ? 1.0f : static_cast<float>(k) / rings;
    const std::size_t step = stride(k);
    const std::size_t count = segments / step;
    std::vector<std::uint32_t> current(count);
    for (std::size_t i = 0; i < count; ++i) current[i] = vertex(rho, i * step, false);
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t n = (i + 1) % count;
      if (k == 1) {
        mesh.indices.insert(mesh.indices.end(), {centre, current[i], current[n]});
      } else if (previous_stride == step) {
        addQuad(mesh, previous[i], current[i], current[n], previous[n]);
      } else if (i % 2 == 0) {  // the inner ring has half the angles: a fan of three
        const std::uint32_t inner_a = previous[i / 2];
        const std::uint32_t inner_b = previous[(i / 2 + 1) % previous.size()];
        const std::uint32_t mid = current[n];
        const std::uint32_t outer_b = current[(i + 2) % count];
        mesh.indices.insert(mesh.indices.end(), {inner_a, current[i], mid, inner_a, mid, inner_b,
                                                 inner_b, mid, outer_b});
      }
    }
    previous = std::move(current);
    previous_stride = step;
  }
}

std::size_t fullStride(int) {
  return 1;
}

void addCap(Mesh& mesh, const HeadGrid& g, HeadChart chart) {
  const bool crown = chart == HeadChart::kCrown;
  const float edge = crown ? kBandTop : kBandBottom;
  const float pole = crown ? 0.5f * kPi : -0.5f * kPi;
  const int rings = crown ? g.crown_rings : g.neck_rings;
  const std::size_t segments = g.azimuths.size();
  // Ring k's circumference is k / rings of the border's: keep at least 3/4 of the border's
  // angular density, halving towards the pole while the count stays even and >= 8.
  auto stride = [&](int k) {
    std::size_t step = 1;
    while (segments % (2 * step) == 0 && segments / (2 * step) >= 8 &&
           static_cast<float>(segments / (2 * step)) >= 0.75f * segments * k / rings) {
      step *= 2;
    }
    return step;
  };
  // Strides may only halve from one ring to the next: clamp from the outside in.
  std::vector<std::size_t> strides(static_cast<std::size_t>(rings) + 1, 1);
  for (int k = rings; k >= 1; --k) {
    strides[k] = k == rings ? stride(k) : std::min(stride(k), 2 * strides[k + 1]);
  }
  addPolarGrid(
      mesh, rings, segments, [&](int k) { return strides[k]; },
      [&](float rho, std::size_t i, bool centre) {
        if (centre) {
          return addSkinVertex(mesh, {0.0f, crown ? 1.0f : -1.0f, 0.0f},
                               head::capUv(chart, 0.0f, 0.0f));
        }
        const float elevation = rho == 1.0f ? edge : pole + (edge - pole) * rho;
        const float azimuth = g.azimuths[i];
        return addSkinVertex(mesh, head::directionAt(azimuth, elevation),
                             head::capUv(chart, rho, azimuth));
      });
}

// An ear flap: its two faces as polar grids sharing the rim's positions; normals come from the
// welded mesh (computeSmoothNormals), so the rim is smooth.
Mesh makeEar(const HeadGrid& g, int side) {
  Mesh ear;
  const HeadChart chart = side > 0 ? HeadChart::kRightEar : HeadChart::kLeftEar;
  for (int face : {1, -1}) {
    const std::size_t first_index = ear.indices.size();
    addPolarGrid(ear, g.ear_rings, static_cast<std::size_t>(g.ear_segments), fullStride,
                 [&](float rho, std::size_t i, bool) {
                   const float alpha = 2.0f * kPi * static_cast<float>(i) / g.ear_segments;
                   ear.positions.push_back(head::earPoint(side, rho, alpha, face));
                   ear.uv0.push_back(head::earUv(chart, rho, alpha, face));
                   return static_cast<std::uint32_t>(ear.positions.size() - 1);
                 });
    // Wind each face counter-clockwise seen from its own side of the flap.
    const glm::vec3 outward = static_cast<float>(face) * head::earOutward(side);
    for (std::size_t k = first_index; k + 2 < ear.indices.size(); k += 3) {
      const glm::vec3& a = ear.positions[ear.indices[k]];
      const glm::vec3& b = ear.positions[ear.indices[k + 1]];
      const glm::vec3& c = ear.positions[ear.indices[k + 2]];
      if (glm::dot(glm::cross(b - a, c - a), outward) < 0.0f)
        std::swap(ear.indices[k + 1], ear.indices[k + 2]);
    }
  }
  computeSmoothNormals(ear);
  return ear;
}

void append(Mesh& into, const Mesh& part) {
  const auto base = static_cast<std::uint32_t>(into.positions.size());
  into.positions.insert(into.positions.end(), part.positions.begin(), part.positions.end());
  into.normals.insert(into.normals.end(), part.normals.begin(), part.normals.end());
  into.uv0.insert(into.uv0.end(), part.uv0.begin(), part.uv0.end());
  for (std::uint32_t i : part.indices) into.indices.push_back(base + i);
}

SceneObject makeSkin(const DefaultHeadOptions& options) {
  SceneObject skin_object;
  skin_object.role = MeshRole::kSkin;
  Mesh& mesh = skin_object.mesh.edit();
  mesh.name = "head";
  const HeadGrid g = headGrid(std::max(options.grid, 4));
  addBand(mesh, g, HeadChart::kFace);
  addBand(mesh, g, HeadChart::kBack);
  addCap(mesh, g, HeadChart::kCrown);
  addCap(mesh, g, HeadChart::kNeck);
  // Wind the skull's triangles counter-clockwise seen from outside: it is star-shaped about
  // the origin, so outside is away from it.
  for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
    const glm::vec3& p0 = mesh.positions[mesh.indices[k]];
    const glm::vec3& p1 = mesh.positions[mesh.indices[k + 1]];
    const glm::vec3& p2 = mesh.positions[mesh.indices[k + 2]];
    if (glm::dot(glm::cross(p1 - p0, p2 - p0), p0 + p1 + p2) < 0.0f) {
      std::swap(mesh.indices[k + 1], mesh.indices[k + 2]);
    }
  }
  append(mesh, makeEar(g, 1));
  append(mesh, makeEar(g, -1));
  computeTangents(mesh, mesh.uv0);

  Material& material = skin_object.material;
  material.name = "skin";
  material.roughness = 0.35f;
  material.specular_intensity = 0.18f;
  material.base_color = head::paintSkinAlbedo(options.albedo_size);
  material.kernel_size_map = head::paintKernelSizeMap(options.kernel_map_size);
  return skin_object;
}

// Two eyeballs, their forward poles on +Z; UVs are the azimuthal-equidistant projection about
// that pole, which the eye albedo is painted in.
SceneObject makeEyes(const DefaultHeadOptions& options) {
  SceneObject eyes;
  eyes.role = MeshRole::kOpaque;
  eyes.mesh.edit().name = "eyes";
  eyes.material.name = "eye";
  eyes.material.roughness = 0.12f;
  eyes.material.specular_intensity = 0.5f;  // wet cornea: a small, bright highlight
  Mesh& mesh = eyes.mesh.edit();
  const int rings = std::max(6, options.grid / 4);
  const int segments = std::max(8, options.grid * 2 / 5);
  for (int side : {1, -1}) {
    const head::Eye eye = head::eyeball(side);
    const std::size_t first_index = mesh.indices.size();
    addPolarGrid(mesh, rings, static_cast<std::size_t>(segments), fullStride,
                 [&](float rho, std::size_t i, bool) {
                   // rho = 1 is not the back pole but the last ring before it: the back is never
                   // seen.
                   const float polar = rho * kPi * (rings - 0.5f) / rings;
                   const float around = 2.0f * kPi * static_cast<float>(i) / segments;
                   const glm::vec3 n(std::sin(polar) * std::cos(around),
                                     std::sin(polar) * std::sin(around), std::cos(polar));
                   mesh.positions.push_back(eye.centre + eye.radius_m * n);
                   mesh.normals.push_back(n);
                   mesh.uv0.push_back(0.5f + 0.5f * (polar / kPi) *
                                                 glm::vec2(std::cos(around), std::sin(around)));
                   return static_cast<std::uint32_t>(mesh.positions.size() - 1);
                 });
    for (std::size_t k = first_index; k + 2 < mesh.indices.size(); k += 3) {
      const glm::vec3& a = mesh.positions[mesh.indices[k]];
      const glm::vec3& b = mesh.positions[mesh.indices[k + 1]];
      const glm::vec3& c = mesh.positions[mesh.indices[k + 2]];
      if (glm::dot(glm::cross(b - a, c - a), a + b + c - 3.0f * eye.centre) < 0.0f) {
        std::swap(mesh.indices[k + 1], mesh.indices[k + 2]);
      }
    }
  }
  eyes.material.base_color = head::paintEyeAlbedo(std::clamp(options.albedo_size / 4, 16, 256));
  return eyes;
}

// A fringe of alpha cards hanging from the hairline over the forehead, a few millimetres off
// the skin: the translucent casters of the hybrid projective shadow method.
SceneObject makeHairFringe() {
  SceneObject hair;
  hair.role = MeshRole::kHair;
  hair.mesh.edit().name = "hair fringe";
  hair.material.name = "hair";
  hair.material.roughness = 0.3f;
  hair.material.specular_intensity = 0.02f;
  Mesh& mesh = hair.mesh.edit();
  constexpr int kCards = 7;
  constexpr int kRows = 6;  // each card bends along the forehead
  for (int c = 0; c < kCards; ++c) {
    const float centre = glm::radians(-42.0f + 84.0f * c / (kCards - 1));
    const float half_width = glm::radians(8.5f);
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (int r = 0; r <= kRows; ++r) {
      const float t = static_cast<float>(r) / kRows;
      const float elevation = glm::radians(47.0f - 19.0f * t);  // hairline down to mid-forehead
      const float lift = 0.004f + 0.004f * t;  // the tips stand further off the skin
      for (int side = 0; side < 2; ++side) {
        const float azimuth = centre + (side ? half_width : -half_width);
        const glm::vec3 d =
            glm::normalize(glm::vec3(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                                     std::cos(azimuth) * std::cos(elevation)));
        mesh.positions.push_back(d * (head::skinRadius(d) + lift));
        mesh.normals.push_back(d);
        mesh.tangents.push_back({std::cos(azimuth), 0.0f, -std::sin(azimuth), 1.0f});
        mesh.uv0.push_back({static_cast<float>(side), t});
      }
    }
    for (int r = 0; r < kRows; ++r) {
      const std::uint32_t a = base + 2 * r;
      mesh.indices.insert(mesh.indices.end(), {a, a + 1, a + 3, a, a + 3, a + 2});
    }
  }
  // Strands: vertical stripes of varying opacity that thin out towards the tips. Dark brown,
  // stored sRGB like any albedo.
  Image strands;
  strands.width = 64;
  strands.height = 128;
  strands.channels = 4;
  strands.pixels.resize(64 * 128 * 4);
  for (int y = 0; y < strands.height; ++y) {
    const float t = (y + 0.5f) / strands.height;
    for (int x = 0; x < strands.width; ++x) {
      const float u = (x + 0.5f) / strands.width;
      // Strands of different lengths: each ends at its own height, so the fringe's lower
      // edge is ragged instead of cut straight.
      const float strand = std::floor(u * 40.0f);
      const float length = 0.65f + 0.35f * (0.5f + 0.5f * std::sin(strand * 12.9898f));
      const float across = 0.5f + 0.5f * std::cos((u * 40.0f - strand - 0.5f) * 2.0f * 3.14159265f);
      const float alpha = across * smoothstep(length, length - 0.25f, t) *
                          smoothstep(0.0f, 0.06f, t) * smoothstep(0.0f, 0.1f, u) *
                          smoothstep(1.0f, 0.9f, u);
      std::uint8_t* p = &strands.pixels[(static_cast<std::size_t>(y) * strands.width + x) * 4];
      p[0] = toByte(srgbEncode(0.09f));
      p[1] = toByte(srgbEncode(0.05f));
      p[2] = toByte(srgbEncode(0.03f));
      p[3] = toByte(alpha * 0.9f);
    }
  }
  hair.material.base_color = std::move(strands);
  return hair;
}

}  // namespace

float defaultHeadRadius(const glm::vec3& d) {
  return head::skinRadius(glm::normalize(d));
}

HeadLandmarks defaultHeadLandmarks() {
  HeadLandmarks l;
  auto onSkin = [](glm::vec3 towards) {
    towards = glm::normalize(towards);
    return towards * head::skinRadius(towards);
  };
  // The nose tip: the front-most skin point on the face's midline.
  l.nose_tip = onSkin({0.0f, 0.0f, 1.0f});
  for (int i = 0; i <= 200; ++i) {
    const glm::vec3 p = onSkin(head::directionAt(0.0f, -0.6f + 0.6f * i / 200.0f));
    if (p.z > l.nose_tip.z) l.nose_tip = p;
  }
  l.mouth_centre = onSkin({0.0f, -0.071f, 0.09f});
  l.chin = onSkin({0.0f, -0.104f, 0.075f});
  const head::Eye eye = head::eyeball(1);
  l.right_eye_centre = eye.centre;
  l.eyeball_radius_m = eye.radius_m;
  l.right_ear_centre = head::earCentre(1);
  l.ear_half_thickness_m = head::earHalfThicknessMax();
  return l;
}

Scene makeDefaultHeadScene(const DefaultHeadOptions& options) {
  Scene scene;
  scene.name = "default-head";
  scene.objects.push_back(makeSkin(options));
  if (options.eyes) scene.objects.push_back(makeEyes(options));
  if (options.hair_fringe) scene.objects.push_back(makeHairFringe());
  scene.lights = defaultLightRig();
  scene.ambient = defaultAmbientLight();

  scene.camera.position = {0.0f, 0.01f, 0.62f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.vertical_fov_deg = 28.0f;
  scene.camera.near_m = 0.05f;
  scene.camera.far_m = 5.0f;
  return scene;
}

std::vector<DirectionalLight> defaultLightRig() {
  DirectionalLight key;
  key.direction = glm::normalize(glm::vec3(-0.55f, 0.45f, 0.70f));
  key.color = glm::vec3(1.0f, 0.96f, 0.9f);
  key.intensity = 1.5f;
  key.casts_shadow = true;
  DirectionalLight fill;
  fill.direction = glm::normalize(glm::vec3(0.8f, 0.1f, 0.45f));
  fill.color = glm::vec3(0.75f, 0.85f, 1.0f);
  fill.intensity = 0.3f;
  return {key, fill};
}

AmbientLight defaultAmbientLight() {
  AmbientLight ambient;
  ambient.sky_irradiance = {0.20f, 0.22f, 0.26f};
  ambient.ground_irradiance = {0.09f, 0.075f, 0.06f};
  return ambient;
}

}  // namespace skin
