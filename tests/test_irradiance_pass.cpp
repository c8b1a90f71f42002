// Paper step 1: a flat quad rasterized in texture space gets Lambert irradiance per texel.
#include <gtest/gtest.h>

#include <cmath>

#include "gl_test_env.hpp"
#include "passes/irradiance_pass.hpp"
#include "passes/mesh_upload.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kSize = 64;

class IrradiancePassTest : public test::GlTest {
 protected:
  std::vector<float> run(const std::vector<glm::vec3>& directions,
                         const std::vector<glm::vec3>& radiance, const TextureFormat& format,
                         float encode_scale) {
    const Mesh quad = test::makeQuad(0.2f, 0.0f, 0.25f, 0.75f);
    MeshBuffer buffer = uploadMesh(quad);
    RenderTarget light_map(kSize, kSize, format, DepthAttachment::kNone, "test light map");
    MeshDraw draw;
    draw.mesh = &buffer;
    Lighting lighting;
    lighting.count = static_cast<int>(directions.size());
    for (int i = 0; i < lighting.count; ++i) {
      lighting.direction[i] = glm::normalize(directions[i]);
      lighting.radiance[i] = radiance[i];
    }
    if (!pass_) pass_ = std::make_unique<IrradiancePass>();
    pass_->run(light_map, {draw}, lighting, encode_scale);
    return light_map.readRgbaFloat();
  }
  // Texel centres strictly inside the quad's UV square [0.25, 0.75].
  static bool inside(int x, int y) {
    auto in = [](int i) { return (i + 0.5f) / kSize > 0.25f && (i + 0.5f) / kSize < 0.75f; };
    return in(x) && in(y);
  }
  static bool outside(int x, int y) {
    auto out = [](int i) { return (i + 1.0f) / kSize <= 0.25f || i / float(kSize) >= 0.75f; };
    return out(x) || out(y);
  }
  std::unique_ptr<IrradiancePass> pass_;
};

TEST_F(IrradiancePassTest, LambertAtKnownAngles) {
  const glm::vec3 radiance(2.0f, 1.0f, 0.5f);
  for (float degrees : {0.0f, 30.0f, 60.0f, 85.0f, 90.0f, 120.0f, 180.0f}) {
    const float a = glm::radians(degrees);
    const auto map = run({{std::sin(a), 0.0f, std::cos(a)}}, {radiance}, formats::kRgba16f, 1.0f);
    const glm::vec3 expected = radiance * std::max(std::cos(a), 0.0f);
    int checked = 0;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const float* t = test::texel(map, kSize, x, y);
        if (inside(x, y)) {
          ++checked;
          for (int c = 0; c < 3; ++c) {
            // Half float keeps 11 significant bits.
            ASSERT_NEAR(t[c], expected[c], 2e-3f * expected[c] + 1e-4f)
                << degrees << " deg, texel " << x << "," << y << " channel " << c;
          }
          ASSERT_EQ(t[3], 1.0f);
        }
      }
    }
    EXPECT_EQ(checked, 32 * 32);  // texels 16..47 in each direction
  }
}

TEST_F(IrradiancePassTest, LightsAddAndUncoveredTexelsStayEmpty) {
  const auto map =
      run({{0, 0, 1}, {1, 0, 1}}, {glm::vec3(0.5f), glm::vec3(0.25f)}, formats::kRgba16f, 1.0f);
  const float expected = 0.5f + 0.25f * std::cos(glm::radians(45.0f));
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const float* t = test::texel(map, kSize, x, y);
      if (inside(x, y)) {
        ASSERT_NEAR(t[1], expected, 2e-3f);
      }
      if (outside(x, y)) {
        ASSERT_EQ(t[0], 0.0f);
        ASSERT_EQ(t[3], 0.0f) << "texel " << x << "," << y << " outside the chart has coverage";
      }
    }
  }
}

TEST_F(IrradiancePassTest, Rgba8StoresScaledIrradianceWithHeadroom) {
  // Irradiance 2.0 would clip in RGBA8; with the encode scale 1/4 it is stored as 0.5.
  const auto map = run({{0, 0, 1}}, {glm::vec3(2.0f)}, formats::kRgba8, 0.25f);
  const float* t = test::texel(map, kSize, kSize / 2, kSize / 2);
  EXPECT_NEAR(t[0], 0.5f, 1.0f / 255.0f);
}

TEST_F(IrradiancePassTest, AtAViewportItShadesTheSameTexelsAndLeavesTheRestAlone) {
  // The view-sized base: (0,0)..(kSize, kSize) of a larger allocation holding an older
  // frame's values. uv 0..1 lands on the viewport, exactly as on a target of that size.
  const auto expected = run({{1, 0, 2}}, {glm::vec3(1.0f, 0.5f, 0.25f)}, formats::kRgba16f, 1.0f);
  constexpr int kAlloc = 96;
  const Mesh quad = test::makeQuad(0.2f, 0.0f, 0.25f, 0.75f);
  MeshBuffer buffer = uploadMesh(quad);
  RenderTarget light_map(kAlloc, kAlloc, formats::kRgba16f, DepthAttachment::kNone, "big map");
  light_map.uploadRgbaFloat(std::vector<float>(kAlloc * kAlloc * 4, 7.0f));
  MeshDraw draw;
  draw.mesh = &buffer;
  Lighting lighting;
  lighting.count = 1;
  lighting.direction[0] = glm::normalize(glm::vec3(1, 0, 2));
  lighting.radiance[0] = glm::vec3(1.0f, 0.5f, 0.25f);
  pass_->run(light_map, kSize, {draw}, lighting, 1.0f);
  const auto got = light_map.readRgbaFloat();
  for (int y = 0; y < kAlloc; ++y) {
    for (int x = 0; x < kAlloc; ++x) {
      const float* g = test::texel(got, kAlloc, x, y);
      if (x >= kSize || y >= kSize) {
        for (int c = 0; c < 4; ++c) ASSERT_EQ(g[c], 7.0f) << "touched outside the viewport";
        continue;
      }
      const float* e = test::texel(expected, kSize, x, y);
      for (int c = 0; c < 4; ++c) ASSERT_EQ(g[c], e[c]) << x << "," << y << " channel " << c;
    }
  }
  EXPECT_THROW(pass_->run(light_map, kAlloc + 32, {draw}, lighting, 1.0f), GlError);
}

}  // namespace
}  // namespace skin
