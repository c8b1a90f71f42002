// The renderer's measurement read-backs, which the bench's accuracy measures are built on: the
// linear final image is the encoded one before tone mapping, diffuse-only drops exactly the
// specular, the unblurred light map is the irradiance pass's output, the stretch and
// kernel-size maps decode to what the blur uses, and the shadow map's depth reads back as the
// depth of the surface that cast it.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/tone_map.hpp"
#include "gl_test_env.hpp"
#include "render/renderer.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr float kSideM = 0.1f;  // the quad's side

// A 10 cm quad facing the camera, lit from straight on (with a shadow-casting light), with a
// strong specular towards the camera.
Scene litQuadScene() {
  SceneObject object = test::skinObject(test::makeQuad(kSideM, 0.0f, 0.125f, 0.875f));
  object.material.base_color_factor = glm::vec4(0.8f, 0.5f, 0.4f, 1.0f);
  object.material.specular_intensity = 1.0f;
  object.material.roughness = 0.3f;
  Scene scene;
  scene.objects.push_back(std::move(object));
  scene.lights = {test::light({0.0f, 0.0f, 1.0f}, 2.0f, true)};
  scene.camera.position = {0.0f, 0.0f, 0.25f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera_from_file = true;
  return scene;
}

RenderSettings settingsFor(Technique technique) {
  RenderSettings s;
  s.technique = technique;
  s.width = kWidth;
  s.height = kHeight;
  s.light_map_size = 128;
  s.shadow_map_size = 128;
  s.blur_passes = 2;
  s.msaa_samples = 1;
  s.cull = false;
  return s;
}

class MeasurementReadback : public test::GlTest {};

TEST_F(MeasurementReadback, LinearImageIsTheEncodedImageBeforeToneMapping) {
  Renderer renderer(caps(), litQuadScene(), settingsFor(Technique::kPlain));
  renderer.renderFrame();
  const std::vector<std::uint8_t> encoded = renderer.finalImageRgba8();
  const std::vector<float> linear = renderer.finalImageLinear(false);
  ASSERT_EQ(linear.size(), static_cast<std::size_t>(kWidth) * kHeight * 3);
  int worst = 0;
  double brightest = 0.0;
  for (std::size_t p = 0; p < static_cast<std::size_t>(kWidth) * kHeight; ++p) {
    for (int c = 0; c < 3; ++c) {
      const float value = linear[3 * p + c];
      brightest = std::max(brightest, static_cast<double>(value));
      const int expected = static_cast<int>(std::lround(srgbEncode(toneMap(value)) * 255.0f));
      worst = std::max(worst, std::abs(expected - encoded[4 * p + c]));
    }
  }
  // The same shading, once rounded to 8 bits: at most one level apart.
  EXPECT_LE(worst, 1);
  EXPECT_GT(brightest, 0.8) << "the specular highlight should reach the tone map's shoulder";
}

TEST_F(MeasurementReadback, DiffuseOnlyIsAlbedoTimesLambert) {
  Renderer renderer(caps(), litQuadScene(), settingsFor(Technique::kPlain));
  renderer.renderFrame();
  const std::vector<float> full = renderer.finalImageLinear(false);
  const std::vector<float> diffuse = renderer.finalImageLinear(true);
  // The centre pixel looks at the quad straight on: N·L = 1, so diffuse = albedo · 2; the specular
  // there is 2 · 0.028 · D(1) / 4 ≈ 0.05.
  const std::size_t centre = (static_cast<std::size_t>(kHeight / 2) * kWidth + kWidth / 2) * 3;
  const float albedo[3] = {0.8f, 0.5f, 0.4f};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(diffuse[centre + c], albedo[c] * 2.0f, 1e-5f) << "channel " << c;
    EXPECT_GT(full[centre + c], diffuse[centre + c] + 0.03f) << "the specular is in the other";
  }
}

TEST_F(MeasurementReadback, UnblurredLightMapIsTheIrradianceAndTheBlurKeepsItConstant) {
  Renderer renderer(caps(), litQuadScene(), settingsFor(Technique::kTextureSpace));
  renderer.keepUnblurredLightMap(true);
  renderer.renderFrame();
  const std::vector<float>& unblurred = renderer.unblurredLightMapLinear();
  const std::vector<float> combined = renderer.lightMapLinear();
  ASSERT_EQ(unblurred.size(), 128u * 128u * 4u);
  ASSERT_EQ(combined.size(), unblurred.size());
  int chart = 0;
  for (int y = 20; y < 108; ++y) {
    for (int x = 20; x < 108; ++x) {  // inside the chart [16, 112) with a margin
      const float* u = test::texel(unblurred, 128, x, y);
      const float* s = test::texel(combined, 128, x, y);
      ASSERT_NEAR(u[3], 1.0f, 1e-6f);
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(u[c], 2.0f, 4e-3f) << x << "," << y;  // half-float storage
        ASSERT_NEAR(s[c] / s[3], 2.0f, 4e-3f) << x << "," << y;
      }
      ++chart;
    }
  }
  EXPECT_EQ(chart, 88 * 88);
  // Outside the chart and its dilation ring nothing was drawn.
  EXPECT_EQ(test::texel(unblurred, 128, 2, 2)[3], 0.0f);
}

TEST_F(MeasurementReadback, StretchAndKernelMapsDecodeToWhatTheBlurUses) {
  Scene scene = litQuadScene();
  Image kernel;
  kernel.width = kernel.height = 8;
  kernel.channels = 1;
  kernel.pixels.assign(64, 64);  // 64/128: half the radius
  scene.objects[0].material.kernel_size_map = kernel;
  Renderer renderer(caps(), scene, settingsFor(Technique::kTextureSpace));
  renderer.renderFrame();
  const Renderer::StretchReadback stretch = renderer.stretchMapDecoded();
  ASSERT_EQ(stretch.size, 128);
  // 100 mm over 0.75 of 128 texels in both directions.
  const double expected_mm = kSideM * 1000.0 / (0.75 * 128);
  const std::size_t centre = 64 * 128 + 64;
  EXPECT_EQ(stretch.coverage[centre], 1.0f);
  EXPECT_EQ(stretch.coverage[0], 0.0f);
  for (int k = 0; k < 2; ++k) {
    // The 8-bit log encoding holds 20 octaves in 255 steps: within half a step, 2.8%.
    EXPECT_NEAR(stretch.mm_per_texel_uv[2 * centre + k] / expected_mm, 1.0, 0.03) << k;
  }
  const std::vector<float> multiplier = renderer.kernelMultiplierPerTexel();
  ASSERT_EQ(multiplier.size(), 128u * 128u);
  for (float m : multiplier) ASSERT_FLOAT_EQ(m, 64.0f * 255.0f / 128.0f / 255.0f);

  Renderer without(caps(), litQuadScene(), settingsFor(Technique::kTextureSpace));
  without.renderFrame();
  EXPECT_TRUE(without.kernelMultiplierPerTexel().empty());
}

TEST_F(MeasurementReadback, ShadowDepthIsTheDepthOfTheCaster) {
  Renderer renderer(caps(), litQuadScene(), settingsFor(Technique::kPlain));
  renderer.renderFrame();
  const std::optional<Renderer::ShadowReadback> shadow = renderer.shadowMapReadback();
  ASSERT_TRUE(shadow.has_value());
  EXPECT_EQ(shadow->light, 0);
  ASSERT_EQ(shadow->size, 128);
  ASSERT_EQ(shadow->depth.size(), 128u * 128u);
  EXPECT_TRUE(shadow->hair_opacity_rgb.empty());
  EXPECT_GT(shadow->normal_offset_m, 0.0);
  // The quad seen along the light (its normal): every texel it covers holds its depth, and
  // world_to_shadow maps its points to the texel they fall in and to that depth (the polygon
  // offset adds 2 units of the 24-bit depth: 1.2e-7).
  int covered = 0;
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 128; ++x) {
      const glm::dvec2 st((x + 0.5) / 128.0, (y + 0.5) / 128.0);
      // Invert world_to_shadow on the quad's plane z = 0: solve for (wx, wy).
      const glm::dmat4& m = shadow->world_to_shadow;
      const glm::dmat2 a(m[0][0], m[0][1], m[1][0], m[1][1]);
      const glm::dvec2 world = glm::inverse(a) * (st - glm::dvec2(m[3][0], m[3][1]));
      const float stored = shadow->depth[static_cast<std::size_t>(y) * 128 + x];
      const bool inside =
          std::abs(world.x) < kSideM / 2 - 1e-3 && std::abs(world.y) < kSideM / 2 - 1e-3;
      const bool outside =
          std::abs(world.x) > kSideM / 2 + 1e-3 || std::abs(world.y) > kSideM / 2 + 1e-3;
      if (inside) {
        const glm::dvec4 p = m * glm::dvec4(world, 0.0, 1.0);
        ASSERT_NEAR(stored, p.z / p.w, 1e-6) << x << "," << y;
        ++covered;
      } else if (outside) {
        ASSERT_EQ(stored, 1.0f) << x << "," << y;  // cleared: nothing there
      }
    }
  }
  EXPECT_GT(covered, 1000);
}

}  // namespace
}  // namespace skin
