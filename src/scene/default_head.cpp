#include "scene/default_head.hpp"

#include <algorithm>
#include <cmath>

#include "base/tone_map.hpp"

namespace skin {
namespace {

// Ellipsoid half-extents of the skull (x: ear to ear, y: chin to crown, z: back to front).
constexpr glm::vec3 kSkull{0.074f, 0.100f, 0.092f};

float gaussian(float x, float sigma) {
  return std::exp(-0.5f * x * x / (sigma * sigma));
}

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Cube face → direction on the unit sphere for face coordinates s, t in [0, 1].
glm::vec3 faceDirection(int face, float s, float t) {
  const float a = 2.0f * s - 1.0f;
  const float b = 2.0f * t - 1.0f;
  glm::vec3 p;
  switch (face) {
    case 0:
      p = {1.0f, b, -a};
      break;  // +X: right ear side
    case 1:
      p = {-1.0f, b, a};
      break;  // -X: left ear side
    case 2:
      p = {a, 1.0f, -b};
      break;  // +Y: crown
    case 3:
      p = {a, -1.0f, b};
      break;  // -Y: under the chin
    case 4:
      p = {a, b, 1.0f};
      break;  // +Z: face
    default:
      p = {-a, b, -1.0f};
      break;  // -Z: back of the head
  }
  return glm::normalize(p);
}

glm::vec3 surfacePoint(const glm::vec3& d) {
  return d * defaultHeadRadius(d);
}

// Outward normal from the surface function by central differences on the sphere, so the
// duplicated vertices along chart seams get identical normals.
glm::vec3 surfaceNormal(const glm::vec3& d) {
  const glm::vec3 helper = std::abs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 t1 = glm::normalize(glm::cross(helper, d));
  const glm::vec3 t2 = glm::cross(d, t1);
  const float eps = 1e-3f;
  const glm::vec3 du =
      surfacePoint(glm::normalize(d + eps * t1)) - surfacePoint(glm::normalize(d - eps * t1));
  const glm::vec3 dv =
      surfacePoint(glm::normalize(d + eps * t2)) - surfacePoint(glm::normalize(d - eps * t2));
  glm::vec3 n = glm::normalize(glm::cross(du, dv));
  if (glm::dot(n, d) < 0.0f) n = -n;
  return n;
}

std::uint8_t toByte(float v) {
  return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

// Inverse of the atlas layout: the chart a UV falls on and its face coordinates. UVs in a
// gutter take the nearest chart's edge, so the textures are dilated into the gutters and
// mipmapping and bilinear filtering never mix a gutter colour into a chart's border.
void atlasToFace(const glm::vec2& uv, int* face, float* s, float* t) {
  float best = 1e9f;
  for (int f = 0; f < 6; ++f) {
    const ChartRect r = defaultHeadChart(f);
    const glm::vec2 st = (uv - r.origin) / r.size;
    const glm::vec2 clamped = glm::clamp(st, glm::vec2(0.0f), glm::vec2(1.0f));
    const float distance = glm::length((st - clamped) * r.size);
    if (distance < best) {
      best = distance;
      *face = f;
      *s = clamped.x;
      *t = clamped.y;
    }
  }
}

// How "ear" a direction is, 0..1.
float earWeight(const glm::vec3& d) {
  const float side = smoothstep(0.55f, 0.85f, std::abs(d.x));
  return side * gaussian(d.y - 0.02f, 0.17f) * gaussian(d.z + 0.06f, 0.14f);
}

// A fringe of alpha cards hanging from the hairline over the forehead, a few millimetres off
// the skin: the translucent casters of the hybrid projective shadow method.
SceneObject makeHairFringe() {
  SceneObject hair;
  hair.role = MeshRole::kHair;
  hair.mesh.name = "hair fringe";
  hair.material.name = "hair";
  hair.material.roughness = 0.3f;
  hair.material.specular_intensity = 0.02f;
  Mesh& mesh = hair.mesh;
  constexpr int kCards = 7;
  constexpr int kRows = 6;  // each card bends along the forehead
  for (int c = 0; c < kCards; ++c) {
    const float centre = glm::radians(-42.0f + 84.0f * c / (kCards - 1));
    const float half_width = glm::radians(8.5f);
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (int r = 0; r <= kRows; ++r) {
      const float t = static_cast<float>(r) / kRows;
      const float elevation = glm::radians(40.0f - 22.0f * t);  // hairline down to mid-forehead
      const float lift = 0.004f + 0.004f * t;  // the tips stand further off the skin
      for (int side = 0; side < 2; ++side) {
        const float azimuth = centre + (side ? half_width : -half_width);
        const glm::vec3 d =
            glm::normalize(glm::vec3(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                                     std::cos(azimuth) * std::cos(elevation)));
        mesh.positions.push_back(d * (defaultHeadRadius(d) + lift));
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
  const glm::vec3 q = d / kSkull;
  float r = 1.0f / std::sqrt(glm::dot(q, q));
  // Nose: a ridge down the middle of the face, widening towards the tip.
  const float front = smoothstep(0.55f, 0.9f, d.z);
  const float nose_profile = gaussian(d.y + 0.12f, 0.13f);
  const float nose_width = 0.05f + 0.04f * smoothstep(0.1f, -0.25f, d.y);
  r += 0.026f * front * nose_profile * gaussian(d.x, nose_width);
  // Brow ridge and chin: small bulges that shape the face's shadows.
  r += 0.006f * front * gaussian(d.y - 0.22f, 0.06f) * gaussian(d.x, 0.35f);
  r += 0.008f * smoothstep(0.4f, 0.8f, d.z) * gaussian(d.y + 0.62f, 0.1f) * gaussian(d.x, 0.22f);
  // Eye sockets: shallow dents beside the nose.
  for (float side : {-1.0f, 1.0f}) {
    r -= 0.007f * front * gaussian(d.y - 0.1f, 0.07f) * gaussian(d.x - side * 0.3f, 0.09f);
  }
  // Ears: thin lobes standing out of the sides.
  r += 0.024f * earWeight(d);
  return r;
}

ChartRect defaultHeadChart(int face) {
  // 3 columns x 2 rows; each chart a square of 0.3 inside a 1/3 cell, so every chart has a
  // gutter of at least 0.0167 (17 texels at 1024) to its neighbours.
  const int column = face % 3;
  const int row = face / 3;
  const float cell = 1.0f / 3.0f;
  const float size = 0.3f;
  const float margin = 0.5f * (cell - size);
  return {{column * cell + margin, row * 0.5f + 0.5f * (0.5f - size)}, size};
}

Scene makeDefaultHeadScene(const DefaultHeadOptions& options) {
  Scene scene;
  scene.name = "default-head";
  SceneObject head;
  head.role = MeshRole::kSkin;
  Mesh& mesh = head.mesh;
  mesh.name = "head";
  const int n = std::max(options.grid, 2);
  for (int face = 0; face < 6; ++face) {
    const ChartRect chart = defaultHeadChart(face);
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        const float s = static_cast<float>(i) / n;
        const float t = static_cast<float>(j) / n;
        const glm::vec3 d = faceDirection(face, s, t);
        mesh.positions.push_back(surfacePoint(d));
        mesh.normals.push_back(surfaceNormal(d));
        mesh.uv0.push_back(chart.origin + chart.size * glm::vec2(s, t));
      }
    }
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const std::uint32_t a = base + static_cast<std::uint32_t>(j * (n + 1) + i);
        const std::uint32_t b = a + 1;
        const std::uint32_t c = a + static_cast<std::uint32_t>(n + 1);
        const std::uint32_t e = c + 1;
        mesh.indices.insert(mesh.indices.end(), {a, b, e, a, e, c});
      }
    }
  }
  // Wind every triangle counter-clockwise seen from outside, whatever the face's orientation.
  for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
    const glm::vec3& p0 = mesh.positions[mesh.indices[k]];
    const glm::vec3& p1 = mesh.positions[mesh.indices[k + 1]];
    const glm::vec3& p2 = mesh.positions[mesh.indices[k + 2]];
    if (glm::dot(glm::cross(p1 - p0, p2 - p0), p0 + p1 + p2) < 0.0f) {
      std::swap(mesh.indices[k + 1], mesh.indices[k + 2]);
    }
  }
  // Tangents: dP/ds of each chart (the u direction), orthogonalised against the normal.
  mesh.tangents.resize(mesh.positions.size());
  for (int face = 0; face < 6; ++face) {
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        const std::size_t k = static_cast<std::size_t>(face) * (n + 1) * (n + 1) + j * (n + 1) + i;
        const float s = static_cast<float>(i) / n;
        const float t = static_cast<float>(j) / n;
        const float h = 1e-3f;
        const glm::vec3 dpds = surfacePoint(faceDirection(face, s + h, t)) -
                               surfacePoint(faceDirection(face, s - h, t));
        const glm::vec3 dpdt = surfacePoint(faceDirection(face, s, t + h)) -
                               surfacePoint(faceDirection(face, s, t - h));
        const glm::vec3 nrm = mesh.normals[k];
        const glm::vec3 tangent = glm::normalize(dpds - nrm * glm::dot(nrm, dpds));
        const float handedness = glm::dot(glm::cross(nrm, tangent), dpdt) < 0.0f ? -1.0f : 1.0f;
        mesh.tangents[k] = glm::vec4(tangent, handedness);
      }
    }
  }

  // Albedo: a warm skin tone, redder on lips and cheeks, slightly darker brows, with a faint
  // pore-scale variation so the blur has detail to soften. Stored sRGB-encoded, as files are.
  Material& material = head.material;
  material.name = "skin";
  material.roughness = 0.35f;
  material.specular_intensity = 0.18f;
  Image albedo;
  albedo.width = albedo.height = options.albedo_size;
  albedo.channels = 4;
  albedo.pixels.resize(static_cast<std::size_t>(albedo.width) * albedo.height * 4);
  Image kernel;
  kernel.width = kernel.height = options.kernel_map_size;
  kernel.channels = 1;
  kernel.pixels.assign(static_cast<std::size_t>(kernel.width) * kernel.height, 128);
  for (int y = 0; y < albedo.height; ++y) {
    for (int x = 0; x < albedo.width; ++x) {
      const glm::vec2 uv((x + 0.5f) / albedo.width, (y + 0.5f) / albedo.height);
      glm::vec3 linear(0.60f, 0.38f, 0.30f);
      int face = 0;
      float s = 0, t = 0;
      atlasToFace(uv, &face, &s, &t);
      {
        const glm::vec3 d = faceDirection(face, s, t);
        const float front = smoothstep(0.6f, 0.9f, d.z);
        const float lips = front * gaussian(d.y + 0.42f, 0.05f) * gaussian(d.x, 0.16f);
        const float cheeks = front * gaussian(d.y + 0.18f, 0.12f) *
                             (gaussian(d.x - 0.38f, 0.12f) + gaussian(d.x + 0.38f, 0.12f));
        const float brows = front * gaussian(d.y - 0.27f, 0.03f) *
                            (gaussian(d.x - 0.3f, 0.1f) + gaussian(d.x + 0.3f, 0.1f));
        const float hairline = smoothstep(0.55f, 0.75f, d.y);
        const float pores = 0.04f * std::sin(uv.x * 900.0f) * std::sin(uv.y * 937.0f);
        linear = glm::mix(linear, glm::vec3(0.55f, 0.18f, 0.16f), std::min(lips * 1.2f, 1.0f));
        linear = glm::mix(linear, glm::vec3(0.62f, 0.30f, 0.26f), 0.5f * cheeks);
        linear = glm::mix(linear, glm::vec3(0.12f, 0.07f, 0.05f), 0.8f * brows);
        linear = glm::mix(linear, glm::vec3(0.10f, 0.06f, 0.04f), 0.85f * hairline);
        linear *= 1.0f + pores;
      }
      std::uint8_t* p = &albedo.pixels[(static_cast<std::size_t>(y) * albedo.width + x) * 4];
      p[0] = toByte(srgbEncode(linear.r));
      p[1] = toByte(srgbEncode(linear.g));
      p[2] = toByte(srgbEncode(linear.b));
      p[3] = 255;
    }
  }
  for (int y = 0; y < kernel.height; ++y) {
    for (int x = 0; x < kernel.width; ++x) {
      const glm::vec2 uv((x + 0.5f) / kernel.width, (y + 0.5f) / kernel.height);
      int face = 0;
      float s = 0, t = 0;
      atlasToFace(uv, &face, &s, &t);
      const float ear = earWeight(faceDirection(face, s, t));
      kernel.pixels[static_cast<std::size_t>(y) * kernel.width + x] =
          toByte((128.0f + 127.0f * ear) / 255.0f);
    }
  }
  material.base_color = std::move(albedo);
  material.kernel_size_map = std::move(kernel);
  scene.objects.push_back(std::move(head));

  if (options.hair_fringe) scene.objects.push_back(makeHairFringe());
  scene.lights = defaultLightRig();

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
