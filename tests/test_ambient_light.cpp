// The sky/ground ambient (scene.hpp's AmbientLight: irradiance ground + (sky - ground)(0.5 +
// 0.5 N.up), a first-order spherical-harmonic environment) wherever the directional lights are
// evaluated: in the light map before the blur (texture-space), directly in the final pass
// (plain, preintegrated), scaled by the occlusion map and nothing else, never added twice.
//
// Tolerances, from what the targets can store:
// - RGBA16F light map: the irradiance pass rounds to a half itself (fp16_store.glsl), but GLES
//   leaves packHalf2x16's rounding open, so a value may land on either neighbouring half: less
//   than one half ulp step, 2^-10 relative, plus fp32 arithmetic far below it (1e-5 absolute).
// - RGBA8 targets: GLES 3.0 §2.1.6.1 lets a unorm store take either of the two nearest 8-bit
//   values, so a stored byte is less than one step from 255 x the exact value; the shader's
//   fp32 arithmetic adds under 0.01 of a step.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "base/tone_map.hpp"
#include "gl_test_env.hpp"
#include "passes/final_pass.hpp"
#include "passes/irradiance_pass.hpp"
#include "passes/mesh_upload.hpp"
#include "passes/preintegrated_lut.hpp"
#include "reference_test_scenes.hpp"
#include "render/renderer.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr float kPi = 3.14159265358979f;
const glm::vec3 kSky(0.9f, 0.6f, 0.3f);
const glm::vec3 kGround(0.1f, 0.2f, 0.35f);
const glm::vec3 kAlbedo(0.6f, 0.5f, 0.4f);  // albedo x sky stays below the tone map's knee
const glm::vec3 kEye(0.0f, 0.0f, 0.5f);     // the final pass's camera, looking down -z

// One half-float step relative, either neighbour (see the top of the file).
constexpr float kHalfStep = 1.0f / 1024.0f;
// One 8-bit step, either neighbour, plus the shader's arithmetic.
constexpr double kByteTolerance = 1.01;

AmbientLight ambient(const glm::vec3& up) {
  AmbientLight a;
  a.sky_irradiance = kSky;
  a.ground_irradiance = kGround;
  a.up = up;
  return a;
}

// The closed form, written out here rather than calling AmbientLight::irradiance.
glm::dvec3 closedForm(const glm::dvec3& n, const glm::dvec3& up) {
  const double sky_weight = 0.5 + 0.5 * glm::dot(n, up);
  return glm::dvec3(kGround) + (glm::dvec3(kSky) - glm::dvec3(kGround)) * sky_weight;
}

// What the final pass writes for linear colour `c`: tone map, sRGB, times 255.
double displayByte(double c) {
  return 255.0 * srgbEncode(toneMap(c));
}

// `up` at `degrees` from +z towards +y: n.up = cos(degrees) on a surface facing +z.
glm::vec3 upAt(float degrees) {
  const float a = degrees * kPi / 180.0f;
  return {0.0f, std::sin(a), std::cos(a)};
}

// A 1x1 or 2x1 8-bit occlusion map (red channel), NEAREST so each texel is its own value.
Texture2D occlusionTexture(const std::vector<std::uint8_t>& red) {
  std::vector<std::uint8_t> rgba;
  for (std::uint8_t r : red) rgba.insert(rgba.end(), {r, r, r, 255});
  return Texture2D(static_cast<int>(red.size()), 1, formats::kRgba8, rgba.data(),
                   {GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE}, "test occlusion map");
}

// Where ray o + t d first meets the mesh (t > 0): the vertex normals interpolated at the hit
// with its barycentrics and normalised, as the rasterizer's perspective-correct varyings and
// shadingNormal() give them. nullopt for a miss.
struct MeshHit {
  double t = std::numeric_limits<double>::infinity();
  glm::dvec3 normal{0.0};
  double n_dot_v = 0.0;
};
std::optional<MeshHit> traceMesh(const Mesh& mesh, const glm::dvec3& o, const glm::dvec3& d) {
  std::optional<MeshHit> best;
  for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const std::uint32_t* idx = &mesh.indices[i];
    const glm::dvec3 a(mesh.positions[idx[0]]), b(mesh.positions[idx[1]]),
        c(mesh.positions[idx[2]]);
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-18) continue;
    const glm::dvec3 s = o - a;
    const double u = glm::dot(s, p) / det;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) / det;
    const double t = glm::dot(e2, q) / det;
    if (u < 0.0 || v < 0.0 || u + v > 1.0 || !(t > 0.0)) continue;
    if (best && t >= best->t) continue;
    const glm::dvec3 n =
        glm::normalize(glm::dvec3(mesh.normals[idx[0]]) * (1.0 - u - v) +
                       glm::dvec3(mesh.normals[idx[1]]) * u + glm::dvec3(mesh.normals[idx[2]]) * v);
    best = MeshHit{t, n, -glm::dot(n, glm::normalize(d))};
  }
  return best;
}

// The triangle of `mesh` whose light-map UVs contain `uv`, and the normal interpolated there
// (the texture-space raster is affine: barycentrics in UV are the varyings' weights).
std::optional<glm::dvec3> normalAtUv(const Mesh& mesh, const glm::dvec2& uv) {
  const auto& uvs = mesh.lightMapUv();
  for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const std::uint32_t* idx = &mesh.indices[i];
    const glm::dvec2 a(uvs[idx[0]]), b(uvs[idx[1]]), c(uvs[idx[2]]);
    const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (std::abs(area) < 1e-18) continue;
    const double wb = ((uv.x - a.x) * (c.y - a.y) - (c.x - a.x) * (uv.y - a.y)) / area;
    const double wc = ((b.x - a.x) * (uv.y - a.y) - (uv.x - a.x) * (b.y - a.y)) / area;
    const double wa = 1.0 - wb - wc;
    // Strictly inside: a texel centre on an edge may be the other triangle's by the
    // rasterization rules, and on the chart's outline neither's.
    if (wa < 1e-6 || wb < 1e-6 || wc < 1e-6) continue;
    return glm::normalize(glm::dvec3(mesh.normals[idx[0]]) * wa +
                          glm::dvec3(mesh.normals[idx[1]]) * wb +
                          glm::dvec3(mesh.normals[idx[2]]) * wc);
  }
  return std::nullopt;
}

// --- the irradiance pass: the light map before the blur ------------------------------------

class AmbientIrradianceTest : public test::GlTest {
 protected:
  static constexpr int kSize = 64;
  std::vector<float> lightMap(const Mesh& mesh, const Lighting& lighting,
                              const TextureFormat& format, float encode_scale,
                              const Texture2D* occlusion = nullptr, float strength = 1.0f) {
    MeshBuffer buffer = uploadMesh(mesh);
    RenderTarget light_map(kSize, kSize, format, DepthAttachment::kNone, "test light map");
    MeshDraw draw;
    draw.mesh = &buffer;
    draw.material.occlusion_map = occlusion;
    draw.material.occlusion_strength = strength;
    const IrradiancePass pass(&format == &formats::kRgba16f);
    pass.run(light_map, {draw}, lighting, encode_scale);
    return light_map.readRgbaFloat();
  }
};

// A sphere's chart holds every normal: each covered texel is the closed form of its own
// interpolated normal, the texels at the poles (top, bottom) and the equator among them.
TEST_F(AmbientIrradianceTest, EverySphereTexelIsTheClosedFormOfItsNormal) {
  const Mesh sphere = test::makeSphereMesh(0.1f, 24, 48);
  const glm::dvec3 up(0.0, 1.0, 0.0);
  Lighting lighting;
  lighting.ambient = ambient(glm::vec3(up));
  for (const TextureFormat* format : {&formats::kRgba16f, &formats::kRgba8}) {
    const bool half = format == &formats::kRgba16f;
    const float encode = half ? 1.0f : 0.25f;  // RGBA8 stores irradiance / 4, as the renderer
    const auto map = lightMap(sphere, lighting, *format, encode);
    double top = -2.0, bottom = 2.0, equator = 2.0;
    int checked = 0;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const auto n = normalAtUv(sphere, {(x + 0.5) / kSize, (y + 0.5) / kSize});
        if (!n) continue;
        ++checked;
        const double n_dot_up = glm::dot(*n, up);
        top = std::max(top, n_dot_up);
        bottom = std::min(bottom, n_dot_up);
        equator = std::min(equator, std::abs(n_dot_up));
        const glm::dvec3 expected = closedForm(*n, up);
        const float* t = test::texel(map, kSize, x, y);
        for (int c = 0; c < 3; ++c) {
          const double tolerance = half ? kHalfStep * expected[c] + 1e-5
                                        : (1.0 + 0.01) / 255.0 / encode;  // one step, decoded
          ASSERT_NEAR(t[c] / encode, expected[c], tolerance)
              << format->name << " texel " << x << "," << y << " n.up " << n_dot_up << " channel "
              << c;
        }
        ASSERT_NEAR(t[3], 1.0f, half ? 0.0f : 0.5f / 255.0f);
      }
    }
    EXPECT_GT(checked, kSize * kSize * 9 / 10);  // the poles' half-empty cells aside
    EXPECT_GT(top, 0.99);                        // next to the north pole
    EXPECT_LT(bottom, -0.99);                    // next to the south pole
    EXPECT_LT(equator, 0.05);                    // on the equator
  }
}

// Zero ambient (whatever its `up`) adds nothing to the lights: Lambert at known angles, the
// closed form the irradiance pass's own tests establish.
TEST_F(AmbientIrradianceTest, ZeroAmbientLeavesTheLambertTerm) {
  const Mesh quad = test::makeQuad(0.2f, 0.0f, 0.25f, 0.75f);
  for (float degrees : {0.0f, 60.0f, 120.0f}) {
    const float a = glm::radians(degrees);
    Lighting lighting;
    lighting.count = 1;
    lighting.direction[0] = {std::sin(a), 0.0f, std::cos(a)};
    lighting.radiance[0] = {2.0f, 1.0f, 0.5f};
    lighting.ambient.up = glm::normalize(glm::vec3(0.3f, 0.9f, 0.1f));
    ASSERT_TRUE(lighting.ambient.isZero());
    const auto map = lightMap(quad, lighting, formats::kRgba16f, 1.0f);
    const glm::vec3 expected = lighting.radiance[0] * std::max(std::cos(a), 0.0f);
    const float* t = test::texel(map, kSize, kSize / 2, kSize / 2);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(t[c], expected[c], kHalfStep * expected[c] + 1e-5f) << degrees << " deg";
    }
  }
}

// glTF's occlusion scales the ambient by 1 + strength (sample - 1) and leaves the light alone;
// it is looked up at the material's uv0, which here runs mirrored to the light-map set.
TEST_F(AmbientIrradianceTest, OcclusionScalesTheAmbientOnlyAtTheMaterialsUv) {
  Mesh quad = test::makeQuad(0.2f, 0.0f);
  quad.uv1 = quad.uv0;
  for (glm::vec2& uv : quad.uv0) uv.x = 1.0f - uv.x;        // uv0 left = light-map right
  const Texture2D occlusion = occlusionTexture({51, 255});  // uv0 u < 0.5: 0.2, else 1
  const float strength = 0.75f;
  const double kept = 1.0 + strength * (51.0 / 255.0 - 1.0);
  Lighting lighting;
  lighting.count = 1;
  lighting.direction[0] = glm::normalize(glm::vec3(0.0f, 0.6f, 0.8f));
  lighting.radiance[0] = glm::vec3(0.5f);
  lighting.ambient = ambient(upAt(60.0f));
  const double light = 0.5 * 0.8;
  const glm::dvec3 sky_share = closedForm({0, 0, 1}, glm::dvec3(upAt(60.0f)));
  const auto occluded = lightMap(quad, lighting, formats::kRgba16f, 1.0f, &occlusion, strength);
  Lighting light_only = lighting;
  light_only.ambient = AmbientLight{};
  const auto light_map = lightMap(quad, light_only, formats::kRgba16f, 1.0f, &occlusion, strength);
  for (int y = 1; y < kSize - 1; ++y) {
    for (int x = 1; x < kSize - 1; ++x) {
      if (x == kSize / 2 - 1 || x == kSize / 2) continue;  // the occlusion map's edge
      // Light-map u > 0.5 is uv0 u < 0.5: the dark occlusion texel.
      const double occ = x >= kSize / 2 ? kept : 1.0;
      const float* t = test::texel(occluded, kSize, x, y);
      const float* l = test::texel(light_map, kSize, x, y);
      for (int c = 0; c < 3; ++c) {
        const double expected = light + sky_share[c] * occ;
        ASSERT_NEAR(t[c], expected, kHalfStep * expected + 1e-5) << x << "," << y << " " << c;
        ASSERT_NEAR(l[c], light, kHalfStep * light + 1e-5) << "the light is occluded too";
      }
    }
  }
}

// --- the final pass: plain and preintegrated add it, texture-space reads it ---------------

class AmbientFinalPassTest : public test::GlTest {
 protected:
  static constexpr int kImage = 64;
  // The final image (bytes, GL rows bottom-up) of `mesh` from (0, 0, 0.5), 30 degrees.
  std::vector<std::uint8_t> render(const Mesh& mesh, const Lighting& lighting, bool preintegrated,
                                   const Texture2D* light_map = nullptr,
                                   const Texture2D* occlusion = nullptr, float strength = 1.0f) {
    MeshBuffer buffer = uploadMesh(mesh);
    MeshDraw draw;
    draw.mesh = &buffer;
    draw.object_to_clip = clip();
    draw.material.base_color = glm::vec4(kAlbedo, 1.0f);
    draw.material.specular_intensity = 0.0f;  // diffuse only
    draw.material.occlusion_map = occlusion;
    draw.material.occlusion_strength = strength;
    draw.use_light_map = light_map != nullptr;
    RenderTarget target(kImage, kImage, formats::kRgba8, DepthAttachment::kRenderbuffer24, "img");
    FinalInputs inputs;
    inputs.light_map = light_map;
    inputs.camera_position_head = kEye;
    inputs.background = glm::vec3(0.0f);
    Texture2D lut;
    if (preintegrated) {
      PreintegratedLutOptions o;
      o.nl_size = 32;
      o.curvature_size = 16;
      o.steps_per_gaussian = 32;
      const PreintegratedLut table = buildPreintegratedLut(o);
      lut_facing_flat_ = glm::dvec3(table.texel(table.width - 1, 0));
      const std::vector<std::uint16_t> halves = table.toRgba16f();
      lut = Texture2D(table.width, table.height, formats::kRgba16f, halves.data(), {}, "lut");
      inputs.preintegrated_lut = &lut;
      inputs.lut_curvature_range_per_mm = {static_cast<float>(table.min_curvature_per_mm),
                                           static_cast<float>(table.max_curvature_per_mm)};
    }
    const FinalPass pass;
    pass.run(target, {draw}, lighting, inputs);
    return target.readRgba8();
  }
  static glm::mat4 clip() {
    return glm::perspective(glm::radians(30.0f), 1.0f, 0.05f, 5.0f) *
           glm::lookAt(kEye, glm::vec3(0.0f), glm::vec3(0, 1, 0));
  }
  // The ray through pixel (x, y), GL's bottom-up rows, from the near to the far plane.
  static std::pair<glm::dvec3, glm::dvec3> pixelRay(int x, int y) {
    const glm::dmat4 inverse = glm::inverse(glm::dmat4(clip()));
    const glm::dvec2 ndc((x + 0.5) / kImage * 2 - 1, (y + 0.5) / kImage * 2 - 1);
    const glm::dvec4 n = inverse * glm::dvec4(ndc, -1.0, 1.0);
    const glm::dvec4 f = inverse * glm::dvec4(ndc, 1.0, 1.0);
    const glm::dvec3 origin = glm::dvec3(n) / n.w;
    return {origin, glm::dvec3(f) / f.w - origin};
  }
  // The pre-integrated LUT's value at N.L = 1 on its flattest row, where a flat quad facing
  // the light looks it up (u = 1 and v = 0 clamp to the edge texel), as the GPU stores it.
  glm::dvec3 lut_facing_flat_{0.0};
};

// Plain and preintegrated: albedo x the closed form at every pixel of a sphere whose normal is
// not grazing, with `up` along +y (the equator across the middle), +z (the top facing the
// camera) and -z (the bottom facing it). Preintegrated gets no curvature lookup for it.
TEST_F(AmbientFinalPassTest, SphereIsAlbedoTimesTheClosedFormAtEveryNormal) {
  const Mesh sphere = test::makeSphereMesh(0.1f, 24, 48);
  for (const bool preintegrated : {false, true}) {
    double top = -2.0, bottom = 2.0, equator = 2.0;
    for (const glm::vec3& up : {glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)}) {
      Lighting lighting;
      lighting.ambient = ambient(up);
      const auto image = render(sphere, lighting, preintegrated);
      int checked = 0;
      for (int y = 0; y < kImage; ++y) {
        for (int x = 0; x < kImage; ++x) {
          const auto [origin, direction] = pixelRay(x, y);
          const auto hit = traceMesh(sphere, origin, direction);
          // Off the silhouette: there rasterization and the ray may pick different triangles.
          if (!hit || hit->n_dot_v < 0.3) continue;
          ++checked;
          const double n_dot_up = glm::dot(hit->normal, glm::dvec3(up));
          top = std::max(top, n_dot_up);
          bottom = std::min(bottom, n_dot_up);
          equator = std::min(equator, std::abs(n_dot_up));
          const glm::dvec3 expected = glm::dvec3(kAlbedo) * closedForm(hit->normal, glm::dvec3(up));
          for (int c = 0; c < 3; ++c) {
            const double got = image[(static_cast<std::size_t>(y) * kImage + x) * 4 + c];
            ASSERT_NEAR(got, displayByte(expected[c]), kByteTolerance)
                << (preintegrated ? "preintegrated" : "plain") << " pixel " << x << "," << y
                << " n.up " << n_dot_up << " channel " << c;
          }
        }
      }
      EXPECT_GT(checked, 400);
    }
    EXPECT_GT(top, 0.999);      // the centre pixel with up = +z
    EXPECT_LT(bottom, -0.999);  // the centre pixel with up = -z
    EXPECT_LT(equator, 0.03);   // the middle rows with up = +y
  }
}

// Skin with a light map takes the ambient from it (the irradiance pass put it there before the
// blur): the final pass must not add it again.
TEST_F(AmbientFinalPassTest, TextureSpaceTakesTheAmbientFromTheLightMapOnly) {
  const Mesh quad = test::makeQuad(0.2f, 0.0f);
  const float stored = 0.5f;
  RenderTarget light_map(16, 16, formats::kRgba16f, DepthAttachment::kNone, "lm");
  std::vector<float> texels(16 * 16 * 4, stored);
  for (std::size_t i = 3; i < texels.size(); i += 4) texels[i] = 1.0f;
  light_map.uploadRgbaFloat(texels);
  Lighting lighting;
  lighting.ambient = ambient(upAt(0.0f));  // sky on the quad: 0.9 extra if added
  const auto image = render(quad, lighting, false, &light_map.texture());
  for (int c = 0; c < 3; ++c) {
    const double got = image[(static_cast<std::size_t>(kImage / 2) * kImage + kImage / 2) * 4 + c];
    EXPECT_NEAR(got, displayByte(kAlbedo[c] * stored), kByteTolerance) << "channel " << c;
  }
}

// The occlusion map scales the final pass's ambient, not its light.
TEST_F(AmbientFinalPassTest, OcclusionScalesTheAmbientNotTheLight) {
  const Mesh quad = test::makeQuad(0.2f, 0.0f);
  const Texture2D occlusion = occlusionTexture({102});  // 0.4
  const float strength = 0.5f;
  const double kept = 1.0 + strength * (102.0 / 255.0 - 1.0);
  for (const bool preintegrated : {false, true}) {
    Lighting lighting;
    lighting.count = 1;
    lighting.direction[0] = {0.0f, 0.0f, 1.0f};
    lighting.radiance[0] = glm::vec3(0.3f);
    lighting.ambient = ambient(upAt(90.0f));  // half sky, half ground on the quad
    const auto image = render(quad, lighting, preintegrated, nullptr, &occlusion, strength);
    const glm::dvec3 ambient_part = closedForm({0, 0, 1}, glm::dvec3(upAt(90.0f)));
    lighting.ambient = AmbientLight{};
    const auto light_image = render(quad, lighting, preintegrated, nullptr, &occlusion, strength);
    const std::size_t centre = (static_cast<std::size_t>(kImage / 2) * kImage + kImage / 2) * 4;
    for (int c = 0; c < 3; ++c) {
      // Pre-integrated, the light is the LUT's value (stored as a half: 2^-11 relative, under
      // 0.02 of a byte here), not exactly N.L.
      const double light = 0.3 * (preintegrated ? lut_facing_flat_[c] : 1.0);
      EXPECT_NEAR(light_image[centre + c], displayByte(kAlbedo[c] * light), kByteTolerance)
          << (preintegrated ? "preintegrated" : "plain") << " light alone, channel " << c;
      EXPECT_NEAR(image[centre + c], displayByte(kAlbedo[c] * (light + ambient_part[c] * kept)),
                  kByteTolerance)
          << (preintegrated ? "preintegrated" : "plain") << " channel " << c;
    }
  }
}

// --- the renderer: Scene::ambient reaches every technique -----------------------------------

class AmbientRendererTest : public test::GlTest {
 protected:
  static constexpr int kImage = 64;
  // Centre pixel (RGB bytes) of a skin quad facing the camera, lit by `scene_ambient` alone
  // (plus `lights`), rendered with `technique`.
  std::vector<std::uint8_t> centre(Technique technique, const AmbientLight& scene_ambient,
                                   const std::vector<DirectionalLight>& lights = {},
                                   const TextureFormat** light_map_format = nullptr) {
    Scene scene;
    SceneObject quad = test::skinObject(test::makeQuad(0.2f, 0.0f, 0.125f, 0.875f));
    quad.material.base_color_factor = glm::vec4(kAlbedo, 1.0f);
    quad.material.specular_intensity = 0.0f;
    scene.objects = {quad};
    scene.lights = lights;
    scene.ambient = scene_ambient;
    scene.camera.position = {0.0f, 0.0f, 0.5f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    scene.camera_from_file = true;
    RenderSettings settings;
    settings.technique = technique;
    settings.width = settings.height = kImage;
    settings.light_map_size = 128;
    settings.light_map_format = LightMapFormatPreference::kRgba16f;
    settings.blur_passes = 2;
    settings.shadow_map_size = 256;
    Renderer renderer(caps(), scene, settings);
    renderer.renderFrame();
    if (light_map_format) *light_map_format = &renderer.lightMapFormat();
    const std::vector<std::uint8_t> image = renderer.finalImageRgba8();
    const std::size_t i = (static_cast<std::size_t>(kImage / 2) * kImage + kImage / 2) * 4;
    return {image[i], image[i + 1], image[i + 2]};
  }
};

// The flat quad's irradiance is one constant, which the blur keeps: every technique shows
// albedo x the closed form, `up` at 0 (sky), 60, 90, 135 and 180 degrees (ground) from its
// normal. Texture-space's blur stores each of its 2 stages and 2 running sums as a half: up to
// 5 half steps relative before the final pass's 8-bit store.
TEST_F(AmbientRendererTest, EveryTechniqueShowsTheClosedFormOnAFlatQuad) {
  for (const Technique technique :
       {Technique::kTextureSpace, Technique::kPlain, Technique::kPreintegrated}) {
    for (const float degrees : {0.0f, 60.0f, 90.0f, 135.0f, 180.0f}) {
      // Not unit length: the renderer normalises it.
      const AmbientLight a = ambient(3.0f * upAt(degrees));
      const TextureFormat* format = nullptr;
      const auto got = centre(technique, a, {}, &format);
      const glm::dvec3 expected =
          glm::dvec3(kAlbedo) * closedForm({0, 0, 1}, glm::dvec3(upAt(degrees)));
      for (int c = 0; c < 3; ++c) {
        double tolerance = kByteTolerance;
        if (technique == Technique::kTextureSpace) {
          ASSERT_STREQ(format->name, formats::kRgba16f.name);
          // Bytes per relative error, times the blur's 5 half steps.
          const double slope = displayByte(expected[c] * 1.001) - displayByte(expected[c]);
          tolerance += slope / 0.001 * 5.0 * kHalfStep;
        }
        EXPECT_NEAR(got[c], displayByte(expected[c]), tolerance)
            << techniqueName(technique) << " " << degrees << " deg, channel " << c;
      }
    }
  }
}

// With the ambient zero (and an `up` set), a light alone is Lambert's albedo x radiance x N.L.
TEST_F(AmbientRendererTest, ZeroAmbientWithALightIsLambert) {
  AmbientLight zero;
  zero.up = glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f));
  const DirectionalLight light = test::light({0.0f, 0.6f, 0.8f}, 0.5f);
  const auto got = centre(Technique::kPlain, zero, {light});
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(got[c], displayByte(kAlbedo[c] * 0.5 * 0.8), kByteTolerance) << "channel " << c;
  }
}

}  // namespace
}  // namespace skin
