// Translucent hair shadows: a hair card between the light and the skin tints and dims exactly
// the texels behind it, by 1 - alpha * (1 - colour) per channel.
#include <gtest/gtest.h>

#include "gl_test_env.hpp"
#include "head_regions.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kSize = 128;

class HairShadowTest : public test::GlTest {
 protected:
  static RenderSettings small() {
    RenderSettings s;
    s.width = 32;
    s.height = 32;
    s.light_map_size = kSize;
    s.blur_passes = 0;
    s.shadow_map_size = 1024;
    s.cull = false;
    return s;
  }
};

TEST_F(HairShadowTest, CardTintsExactlyTheTexelsBehindIt) {
  Scene scene;
  scene.objects.push_back(test::skinObject(test::makeQuad(0.2f, 0.0f)));
  SceneObject card;
  card.mesh = test::makeQuad(0.06f, 0.05f);
  card.role = MeshRole::kHair;
  card.material.base_color_factor = glm::vec4(0.8f, 0.5f, 0.2f, 0.5f);
  scene.objects.push_back(std::move(card));
  scene.lights = {test::light({0, 0, 1}, 1.0f, true)};
  Renderer r(caps(), scene, small());
  const FrameStats stats = r.renderFrame();
  ASSERT_EQ(stats.passes[1].pass, "hair_shadow");
  const auto map = r.lightMapLinear();
  // Opacity 0.5 * (1 - (0.8, 0.5, 0.2)) = (0.1, 0.25, 0.4): the light left is (0.9, 0.75, 0.6).
  const glm::vec3 behind(0.9f, 0.75f, 0.6f);
  int inside = 0, outside = 0;
  const float texel_m = 0.2f / kSize;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const glm::vec2 p((x + 0.5f) * texel_m - 0.1f, (y + 0.5f) * texel_m - 0.1f);
      const float d = std::max(std::abs(p.x), std::abs(p.y)) - 0.03f;
      const float* t = test::texel(map, kSize, x, y);
      if (d < -2 * texel_m) {
        // 8-bit opacity target: within 1/255 of the exact transmittance.
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(t[c], behind[c], 6e-3f) << x << "," << y;
        ++inside;
      } else if (d > 2 * texel_m) {
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(t[c], 1.0f, 2e-3f) << x << "," << y;
        ++outside;
      }
    }
  }
  EXPECT_GT(inside, 30 * 30);
  EXPECT_GT(outside, kSize * kSize / 2);
}

TEST_F(HairShadowTest, NoHairNoHairPassAndNoOpacityTarget) {
  Scene scene;
  scene.objects.push_back(test::skinObject(test::makeQuad(0.2f, 0.0f)));
  scene.lights = {test::light({0, 0, 1}, 1.0f, true)};
  Renderer with_none(caps(), scene, small());
  const FrameStats stats = with_none.renderFrame();
  for (const auto& p : stats.passes) EXPECT_NE(p.pass, "hair_shadow");
  EXPECT_FALSE(with_none.plan().hair_shadow);
}

TEST_F(HairShadowTest, DefaultHeadsFringeDimsTheForehead) {
  RenderSettings s = small();
  s.light_map_size = 256;
  auto foreheadLight = [&](bool hair) {
    Scene scene = makeDefaultHeadScene({24, 128, 64, hair});
    scene.ambient = {};  // the shadowed lights alone: the ambient is unshadowed
    Renderer r(caps(), scene, s);
    r.renderFrame();
    const auto map = r.lightMapLinear();
    // Sum over the forehead under the fringe: the cards hang from elevation 47 to 28 degrees
    // over azimuths within 50 degrees of the midline.
    double sum = 0;
    for (int y = 0; y < 256; ++y) {
      for (int x = 0; x < 256; ++x) {
        const test::HeadTexel t = test::headTexel(x, y, 256);
        if (!t.on_skin || std::abs(t.azimuth_deg) > 40.0f || t.elevation_deg < 30.0f ||
            t.elevation_deg > 45.0f) {
          continue;
        }
        sum += test::texel(map, 256, x, y)[1];
      }
    }
    return sum;
  };
  const double bare = foreheadLight(false);
  const double fringe = foreheadLight(true);
  EXPECT_LT(fringe, 0.9 * bare);
  EXPECT_GT(fringe, 0.2 * bare);  // translucent: light gets through between the strands
}

}  // namespace
}  // namespace skin
