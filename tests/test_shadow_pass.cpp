// Paper step 2: a known occluder dims exactly the light-map texels in its shadow (before blur).
#include <gtest/gtest.h>

#include <cmath>

#include "gl_test_env.hpp"
#include "render/renderer.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kSize = 128;
constexpr float kGround = 0.2f;     // ground quad side, m (UVs 0..1)
constexpr float kOccluder = 0.06f;  // occluder side, m
constexpr float kHeight = 0.05f;    // occluder height above the ground, m

class ShadowPassTest : public test::GlTest {
 protected:
  // Light map of the ground under an occluder, lit by one shadow-casting light.
  std::vector<float> lightMap(const glm::vec3& towards_light, bool occluder_present) {
    Scene scene;
    scene.objects.push_back(test::skinObject(test::makeQuad(kGround, 0.0f)));
    if (occluder_present) {
      SceneObject occluder;
      occluder.mesh = test::makeQuad(kOccluder, kHeight);
      occluder.role = MeshRole::kOpaque;  // casts, but has no texels of its own
      scene.objects.push_back(std::move(occluder));
    }
    scene.lights = {test::light(towards_light, 1.0f, true)};
    RenderSettings settings;
    settings.width = 32;
    settings.height = 32;
    settings.light_map_size = kSize;
    settings.blur_passes = 0;
    settings.shadow_map_size = 1024;
    Renderer renderer(caps(), scene, settings);
    renderer.renderFrame();
    return renderer.lightMapLinear();
  }

  // Signed distance (m) from a ground point to the occluder's footprint along the light:
  // negative inside the shadow.
  static float footprintDistance(glm::vec2 p, const glm::vec3& l) {
    const glm::vec2 shift = glm::vec2(l.x, l.y) / l.z * kHeight;  // ground -> occluder plane
    const glm::vec2 q = glm::abs(p + shift) - glm::vec2(kOccluder / 2);
    return std::max(q.x, q.y);
  }

  void expectExactFootprint(const glm::vec3& towards_light) {
    const glm::vec3 l = glm::normalize(towards_light);
    const auto map = lightMap(l, true);
    const float lit = l.z;  // N.L on the ground
    const float texel_m = kGround / kSize;
    int shadowed = 0, lit_count = 0;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const glm::vec2 p((x + 0.5f) * texel_m - kGround / 2, (y + 0.5f) * texel_m - kGround / 2);
        const float d = footprintDistance(p, l);
        const float value = test::texel(map, kSize, x, y)[0];
        // Away from the footprint's edge by two texels, the answer is exact: 0 or N.L.
        if (d < -2 * texel_m) {
          ASSERT_NEAR(value, 0.0f, 1e-3f) << "texel " << x << "," << y << " should be in shadow";
          ++shadowed;
        } else if (d > 2 * texel_m) {
          ASSERT_NEAR(value, lit, 2e-3f) << "texel " << x << "," << y << " should be lit";
          ++lit_count;
        }
      }
    }
    // The footprint is 0.06 m = 38 texels across: about 34^2 texels well inside it.
    EXPECT_GT(shadowed, 30 * 30);
    EXPECT_GT(lit_count, kSize * kSize / 2);
  }
};

TEST_F(ShadowPassTest, OccluderStraightAboveShadowsTheTexelsBelowIt) {
  expectExactFootprint({0.0f, 0.0f, 1.0f});
}

TEST_F(ShadowPassTest, ObliqueLightShiftsTheFootprintByHeightTimesTangent) {
  // Footprint moves by 0.05 m * 0.6/0.8 = 37.5 mm against the light's x.
  expectExactFootprint({0.6f, 0.0f, 0.8f});
}

TEST_F(ShadowPassTest, NoOccluderNoShadowNoAcne) {
  const glm::vec3 l = glm::normalize(glm::vec3(0.3f, 0.2f, 0.9f));
  const auto map = lightMap(l, false);
  for (int y = 1; y < kSize - 1; ++y) {
    for (int x = 1; x < kSize - 1; ++x) {
      ASSERT_NEAR(test::texel(map, kSize, x, y)[0], l.z, 2e-3f) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace skin
