#include "scene/head/head_textures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

#include "base/tone_map.hpp"
#include "scene/head/head_atlas.hpp"
#include "scene/head/head_math.hpp"
#include "scene/head/head_shape.hpp"

namespace skin::head {
namespace {

// Value noise in [-1, 1] over a hashed integer lattice, quintic-interpolated: smooth, with no
// period a viewer could see (a sum of sines shows as a regular check).
float latticeValue(int x, int y, int z) {
  auto h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^
           static_cast<std::uint32_t>(y) * 0xd8163841u ^
           static_cast<std::uint32_t>(z) * 0xcb1ab31fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffffu) / 32767.5f - 1.0f;
}
float valueNoise(const glm::vec3& p) {
  const glm::vec3 cell = glm::floor(p);
  const glm::vec3 f = p - cell;
  const glm::vec3 w = f * f * f * (f * (f * 6.0f - 15.0f) + 10.0f);
  const int x = static_cast<int>(cell.x), y = static_cast<int>(cell.y),
            z = static_cast<int>(cell.z);
  float result = 0.0f;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    const float weight =
        (dx ? w.x : 1.0f - w.x) * (dy ? w.y : 1.0f - w.y) * (dz ? w.z : 1.0f - w.z);
    result += weight * latticeValue(x + dx, y + dy, z + dz);
  }
  return result;
}

// Height (metres) of the hairline by azimuth from the face (degrees, either side): high on the
// forehead, down in front of the ears (the sideburns), above the ears, low at the nape.
float hairlineHeight(float azimuth_deg) {
  static constexpr std::array<glm::vec2, 9> kTable{{{0.0f, 0.070f},
                                                    {35.0f, 0.066f},
                                                    {55.0f, 0.050f},
                                                    {74.0f, 0.028f},
                                                    {82.0f, -0.008f},
                                                    {89.0f, -0.008f},
                                                    {97.0f, 0.029f},
                                                    {130.0f, -0.030f},
                                                    {180.0f, -0.050f}}};
  const float a = std::min(std::abs(azimuth_deg), 180.0f);
  for (std::size_t i = 1; i < kTable.size(); ++i) {
    if (a <= kTable[i].x) {
      const float t = (a - kTable[i - 1].x) / (kTable[i].x - kTable[i - 1].x);
      return kTable[i - 1].y + t * (kTable[i].y - kTable[i - 1].y);
    }
  }
  return kTable.back().y;
}

glm::vec3 mix(const glm::vec3& a, const glm::vec3& b, float t) {
  return a + (b - a) * std::clamp(t, 0.0f, 1.0f);
}

// The face's tints and hair (brows, lashes), where FaceCoordinates::front > 0.
glm::vec3 faceAlbedo(glm::vec3 albedo, const FaceCoordinates& f, const glm::vec3& p, float mottle) {
  const float au = std::abs(f.u);
  const float cheeks = f.front * gaussian(au - 0.042f, 0.016f) * gaussian(f.v + 0.030f, 0.016f);
  const float nose_tip = f.front * gaussian(f.u, 0.010f) * gaussian(f.v + 0.036f, 0.010f);
  albedo = mix(albedo, glm::vec3(0.63f, 0.30f, 0.26f), 0.45f * cheeks);
  albedo = mix(albedo, glm::vec3(0.62f, 0.32f, 0.27f), 0.30f * nose_tip);
  const float lips = smoothstep(0.15f, 0.8f, lipWeight(f));
  albedo = mix(albedo, glm::vec3(0.52f, 0.21f, 0.18f) * (1.0f + 0.04f * mottle), 0.8f * lips);

  // Brows: arcs above the eyes, tapering at both ends, broken up by strand-scale noise.
  const float arch = 1.0f - std::pow((au - 0.030f) / 0.022f, 2.0f);
  const float brow = f.front * gaussian(f.v - (0.026f + 0.004f * arch), 0.0035f) *
                     smoothstep(0.010f, 0.016f, au) * smoothstep(0.056f, 0.046f, au);
  const float strands = 0.6f + 0.4f * valueNoise(glm::vec3(p.x / 0.0008f, p.y / 0.004f, 3.0f));
  albedo = mix(albedo, glm::vec3(0.09f, 0.06f, 0.04f), 0.85f * brow * strands);
  // Lash line along the upper lid margin.
  const float ring = eyeRingParameter(f);
  const float upper_lid = f.front * gaussian(ring - 0.93f, 0.05f) *
                          smoothstep(0.0f, 0.003f, f.v - 0.0045f) * gaussian(au - 0.032f, 0.016f);
  return mix(albedo, glm::vec3(0.12f, 0.07f, 0.05f), 0.6f * upper_lid);
}

// Short hair above the hairline, its edge broken up.
glm::vec3 hairAlbedo(const glm::vec3& albedo, const SurfaceSample& s, const glm::vec3& p) {
  const float azimuth_deg = std::atan2(s.direction.x, s.direction.z) * 180.0f / kPi;
  const float line = hairlineHeight(azimuth_deg);
  if (p.y < line - 0.007f) return albedo;  // below the edge however its noise moves it
  const float edge = line + 0.003f * valueNoise(p / 0.004f + glm::vec3(9.0f));
  const float strands = 0.6f + 0.4f * valueNoise(glm::vec3(p.x / 0.0008f, p.y / 0.004f, 3.0f));
  const float hair = smoothstep(edge - 0.003f, edge + 0.005f, p.y);
  const glm::vec3 hair_colour = glm::vec3(0.07f, 0.045f, 0.03f) * (1.0f + 0.3f * strands);
  return mix(albedo, hair_colour, 0.92f * hair);
}

// Linear albedo of the skin at a texel's surface point.
glm::vec3 skinAlbedo(const SurfaceSample& s) {
  const glm::vec3 p = s.position;
  // Low-frequency blotches (2 cm), mottling (6 mm) and fine grain (1.5 mm), in world units so
  // every chart gets the same statistics whatever its texel density.
  const float blotch = valueNoise(p / 0.020f);
  const float mottle = valueNoise(p / 0.006f + glm::vec3(17.0f));
  const float grain = valueNoise(p / 0.0015f + glm::vec3(41.0f));
  glm::vec3 albedo(0.60f, 0.38f, 0.30f);
  albedo *= 1.0f + 0.05f * blotch + 0.03f * mottle + 0.025f * grain;
  albedo.r *= 1.0f + 0.03f * valueNoise(p / 0.03f + glm::vec3(5.0f));
  if (s.ear) return mix(albedo, glm::vec3(0.62f, 0.33f, 0.28f), 0.35f);

  const FaceCoordinates f = faceCoordinates(s.direction, glm::length(p));
  if (f.front > 0.0f) albedo = faceAlbedo(albedo, f, p, mottle);
  return hairAlbedo(albedo, s, p);
}

// Runs rows(y0, y1) over [0, height) split across the machine's cores: painting a 1024² albedo
// is most of the head's start-up time, and every row is independent.
void forRowBands(int height, const std::function<void(int, int)>& rows) {
  const int threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1,
                                 std::max(1, height / 16));
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) {
    workers.emplace_back(rows, height * t / threads, height * (t + 1) / threads);
  }
  rows(0, height / threads);
  for (auto& w : workers) w.join();
}

}  // namespace

Image paintSkinAlbedo(int size) {
  Image image;
  image.width = image.height = size;
  image.channels = 4;
  image.pixels.resize(static_cast<std::size_t>(size) * size * 4);
  forRowBands(size, [&image, size](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < size; ++x) {
        const glm::vec2 uv((x + 0.5f) / size, (y + 0.5f) / size);
        const glm::vec3 linear = skinAlbedo(surfaceAt(uv));
        std::uint8_t* px = &image.pixels[(static_cast<std::size_t>(y) * size + x) * 4];
        px[0] = toByte(srgbEncode(linear.r));
        px[1] = toByte(srgbEncode(linear.g));
        px[2] = toByte(srgbEncode(linear.b));
        px[3] = 255;
      }
    }
  });
  return image;
}

Image paintKernelSizeMap(int size) {
  Image image;
  image.width = image.height = size;
  image.channels = 1;
  image.pixels.resize(static_cast<std::size_t>(size) * size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const SurfaceSample s = surfaceAt({(x + 0.5f) / size, (y + 0.5f) / size});
      float multiplier = 1.0f;  // 128 encodes 1x, 255 encodes 2x
      if (s.ear) {
        multiplier = 2.0f;
      } else {
        const FaceCoordinates f = faceCoordinates(s.direction);
        const float tip = gaussian(f.u, 0.011f) * gaussian(f.v + 0.036f, 0.011f);
        const float alae =
            gaussian(std::abs(f.u) - 0.0155f, 0.006f) * gaussian(f.v + 0.043f, 0.006f);
        multiplier += f.front * (0.45f * tip + 0.25f * alae);
      }
      image.pixels[static_cast<std::size_t>(y) * size + x] = toByte(multiplier * 128.0f / 255.0f);
    }
  }
  return image;
}

Image paintEyeAlbedo(int size) {
  Image image;
  image.width = image.height = size;
  image.channels = 4;
  image.pixels.resize(static_cast<std::size_t>(size) * size * 4);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const glm::vec2 e = 2.0f * glm::vec2((x + 0.5f) / size, (y + 0.5f) / size) - 1.0f;
      const float polar_deg = std::min(glm::length(e), 1.0f) * 180.0f;
      const float around = std::atan2(e.y, e.x);
      // Sclera, veined faintly towards the back; an iris of 31 degrees (12 mm on a 24 mm
      // eyeball) with radial fibres and a dark limbal ring; a 4 mm pupil.
      glm::vec3 c = mix(glm::vec3(0.78f, 0.74f, 0.70f), glm::vec3(0.75f, 0.58f, 0.52f),
                        smoothstep(45.0f, 110.0f, polar_deg));
      // Fibres: noise around the pupil, sampled on a circle so it has no seam where the angle
      // wraps.
      const float fibres =
          0.5f + 0.5f * valueNoise(glm::vec3(6.0f * std::cos(around), 6.0f * std::sin(around),
                                             polar_deg * 0.15f));
      const glm::vec3 iris =
          mix(glm::vec3(0.16f, 0.10f, 0.05f), glm::vec3(0.30f, 0.22f, 0.10f), fibres);
      c = mix(c, iris, smoothstep(32.0f, 30.0f, polar_deg));
      c = mix(c, glm::vec3(0.06f, 0.05f, 0.04f), 0.7f * gaussian(polar_deg - 30.0f, 1.5f));
      c = mix(c, glm::vec3(0.01f), smoothstep(10.5f, 9.5f, polar_deg));
      std::uint8_t* px = &image.pixels[(static_cast<std::size_t>(y) * size + x) * 4];
      px[0] = toByte(srgbEncode(c.r));
      px[1] = toByte(srgbEncode(c.g));
      px[2] = toByte(srgbEncode(c.b));
      px[3] = 255;
    }
  }
  return image;
}

}  // namespace skin::head
