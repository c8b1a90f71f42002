// Paper step 4: the shadow caster's specular is attenuated by the blurred light map's
// luminance, and unattenuated it is the Kelemen/Szirmay-Kalos lobe.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

#include "base/image_io.hpp"
#include "gl_test_env.hpp"
#include "passes/final_pass.hpp"
#include "passes/mesh_upload.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kImage = 96;
constexpr int kLightMap = 64;
constexpr float kRadiance =
    40.0f;  // bright enough that the specular lobe is well above 8-bit steps
constexpr float kRoughness = 0.3f;
constexpr float kRho = 0.18f;

// CPU version of final.frag's kelemenSzirmayKalos.
float ksk(glm::vec3 n, glm::vec3 l, glm::vec3 v) {
  const float n_dot_l = glm::dot(n, l);
  if (n_dot_l <= 0.0f) return 0.0f;
  const glm::vec3 h = l + v;
  const glm::vec3 hu = glm::normalize(h);
  const float c = glm::dot(n, hu);
  const float m2 = kRoughness * kRoughness;
  const float beckmann =
      std::exp((c * c - 1.0f) / (c * c * m2)) / (3.14159265f * m2 * c * c * c * c);
  const float fresnel = 0.028f + 0.972f * std::pow(1.0f - glm::dot(v, hu), 5.0f);
  return n_dot_l * kRho * beckmann * fresnel / glm::dot(h, h);
}

class FinalPassTest : public test::GlTest {
 protected:
  // Specular-only image (black albedo) of a quad facing the camera, with the light map's left
  // half (u < 0.5) carrying `left_visibility` of the key light and the right half all of it.
  std::vector<float> render(float left_visibility) {
    const Mesh quad = test::makeQuad(0.2f, 0.0f);
    MeshBuffer buffer = uploadMesh(quad);
    const glm::vec3 eye(0.0f, 0.0f, 0.5f);
    const glm::mat4 clip = glm::perspective(glm::radians(30.0f), 1.0f, 0.05f, 5.0f) *
                           glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0, 1, 0));
    MeshDraw draw;
    draw.mesh = &buffer;
    draw.object_to_clip = clip;
    draw.material.base_color = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    draw.material.roughness = kRoughness;
    draw.material.specular_intensity = kRho;
    draw.use_light_map = true;
    Lighting lighting;
    lighting.count = 1;
    lighting.direction[0] = key_;
    lighting.radiance[0] = glm::vec3(kRadiance);
    lighting.shadow_light = 0;
    DepthTarget shadow(16, false, "unused shadow map");
    lighting.shadow_map = &shadow;
    // The blurred light map: the key's irradiance N.L * radiance, times the visibility.
    RenderTarget light_map(kLightMap, kLightMap, formats::kRgba16f, DepthAttachment::kNone, "lm");
    std::vector<float> lm(kLightMap * kLightMap * 4);
    for (int y = 0; y < kLightMap; ++y) {
      for (int x = 0; x < kLightMap; ++x) {
        const float vis = x < kLightMap / 2 ? left_visibility : 1.0f;
        float* t = &lm[(y * kLightMap + x) * 4];
        t[0] = t[1] = t[2] = kRadiance * key_.z * vis;
        t[3] = 1.0f;
      }
    }
    light_map.uploadRgbaFloat(lm);
    RenderTarget target(kImage, kImage, formats::kRgba8, DepthAttachment::kRenderbuffer24, "image");
    FinalPass pass;
    FinalInputs inputs;
    inputs.light_map = &light_map.texture();
    inputs.camera_position_head = eye;
    inputs.background = glm::vec3(0.0f);
    pass.run(target, {draw}, lighting, inputs);
    // Back to linear: the values stay below the tone map's knee, where it is the identity.
    const auto bytes = target.readRgba8();
    std::vector<float> linear(kImage * kImage);
    for (int i = 0; i < kImage * kImage; ++i) linear[i] = srgbDecode(bytes[i * 4 + 1] / 255.0f);
    return linear;
  }
  // Where the camera ray through pixel (x, y) meets the plane z = 0 (GL's bottom-up rows).
  static glm::vec3 surfacePoint(int x, int y) {
    const float t = std::tan(glm::radians(15.0f));
    const glm::vec2 ndc((x + 0.5f) / kImage * 2 - 1, (y + 0.5f) / kImage * 2 - 1);
    const glm::vec3 dir = glm::normalize(glm::vec3(ndc * t, -1.0f));
    const float s = 0.5f / -dir.z;
    return glm::vec3(0, 0, 0.5f) + s * dir;
  }
  // The key light lies in the y-z plane, so the image is mirror-symmetric in x.
  glm::vec3 key_ = glm::normalize(glm::vec3(0.0f, -0.35f, 1.0f));
};

TEST_F(FinalPassTest, UnshadowedSpecularIsTheKelemenSzirmayKalosLobe) {
  const auto image = render(1.0f);
  int checked = 0;
  for (int y = 0; y < kImage; ++y) {
    for (int x = 0; x < kImage; ++x) {
      const glm::vec3 p = surfacePoint(x, y);
      if (std::abs(p.x) > 0.095f || std::abs(p.y) > 0.095f) continue;
      const glm::vec3 v = glm::normalize(glm::vec3(0, 0, 0.5f) - p);
      const float expected = kRadiance * ksk({0, 0, 1}, key_, v);
      if (expected > 0.7f) continue;  // stay below the tone map's knee
      // 8-bit sRGB steps are ~1% of the value; Beckmann is steep, so allow 4% + 2 steps.
      ASSERT_NEAR(image[y * kImage + x], expected, 0.04f * expected + 0.004f) << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, kImage * kImage / 3);
}

TEST_F(FinalPassTest, ShadowedSideSpecularIsScaledByBlurredLightMapLuminance) {
  for (float visibility : {0.0f, 0.25f, 0.5f}) {
    const auto image = render(visibility);
    int checked = 0;
    for (int y = 0; y < kImage; ++y) {
      for (int x = 0; x < kImage / 2 - 4; ++x) {
        const int mirror = kImage - 1 - x;  // same specular when unattenuated
        const float lit = image[y * kImage + mirror];
        if (lit < 0.02f) continue;
        ASSERT_NEAR(image[y * kImage + x], visibility * lit, 0.04f * lit + 0.004f)
            << "visibility " << visibility << " at " << x << "," << y;
        ++checked;
      }
    }
    EXPECT_GT(checked, 50) << visibility;
  }
}

}  // namespace
}  // namespace skin
