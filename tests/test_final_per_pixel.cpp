// Issue 14, item 1: the final pass computes stage 0 of d'Eon's sum per pixel (and the stages
// folded into it, with the shadow filtered wider) and adds the blurred stages from their own
// levels; the shadow caster's specular is shadowed per pixel or by the diffuse's luminance.
// Every expectation is computed here on the CPU from the plane's closed form.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <memory>

#include "gl_test_env.hpp"
#include "passes/final_pass.hpp"
#include "passes/irradiance_pass.hpp"
#include "passes/mesh_upload.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kImage = 96;
constexpr float kSide = 0.2f;  // the plane z = 0, UVs [0, 1] over it
constexpr float kHalfFovDeg = 15.0f;
const glm::vec3 kEye(0.0f, 0.0f, 0.5f);

// Bilinear PCF of a step on a texel boundary: a ramp 1 texel wide, centred on the boundary.
float pcfRamp(float texels_past_edge) {
  return std::clamp(texels_past_edge + 0.5f, 0.0f, 1.0f);
}

float gaussianCdf(float x, float sd) {
  return 0.5f * (1.0f + std::erf(x / (sd * std::sqrt(2.0f))));
}

// The folded filter across a straight edge on a texel boundary, `texels_past_edge` along
// `axis` (unit): the mean of the taps' PCF ramps.
float foldedStaircase(float texels_past_edge, float sigma, glm::vec2 axis) {
  const auto taps = foldedShadowTapOffsets();
  float sum = 0.0f;
  for (const glm::vec2& tap : taps) sum += pcfRamp(texels_past_edge + sigma * glm::dot(tap, axis));
  return sum / taps.size();
}

// The largest difference between that and the step through a Gaussian of sigma^2 + 1/12.
float staircaseVsGaussian(float sigma, glm::vec2 axis) {
  const float sd = std::sqrt(sigma * sigma + 1.0f / 12.0f);
  float worst = 0.0f;
  for (float t = -6 * sd; t <= 6 * sd; t += 0.01f) {
    worst = std::max(worst, std::abs(foldedStaircase(t, sigma, axis) - gaussianCdf(t, sd)));
  }
  return worst;
}

class FinalPerPixelTest : public test::GlTest {
 protected:
  void SetUp() override {
    test::GlTest::SetUp();
    if (IsSkipped()) return;
    if (!caps().float_render_targets && !caps().half_float_render_targets) {
      GTEST_SKIP() << "no float colour attachments to read the linear image from";
    }
    quad_ = std::make_unique<MeshBuffer>(uploadMesh(test::makeQuad(kSide, 0.0f)));
    draw_.mesh = quad_.get();
    draw_.object_to_clip = glm::perspective(glm::radians(2 * kHalfFovDeg), 1.0f, 0.05f, 5.0f) *
                           glm::lookAt(kEye, glm::vec3(0.0f), glm::vec3(0, 1, 0));
    // Shadow-map coordinates: the plane's (x, y) onto [0, 1]^2, depth 0.5 everywhere.
    glm::mat4 to_shadow(0.0f);
    to_shadow[0][0] = 1.0f / kSide;
    to_shadow[1][1] = 1.0f / kSide;
    to_shadow[3] = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    draw_.object_to_shadow = to_shadow;
    draw_.use_light_map = true;
    draw_.material.base_color = glm::vec4(kAlbedo, 1.0f);
  }

  // A shadow map of `size` texels whose texels x < shadowed_columns hold depth 0 (in front of
  // the plane: shadow) and the rest depth 1 (lit).
  std::unique_ptr<DepthTarget> shadowMap(int size, int shadowed_columns) {
    auto shadow = std::make_unique<DepthTarget>(size, false, "test shadow map");
    shadow->bindForDrawing();
    glDepthMask(GL_TRUE);
    glClearDepthf(1.0f);
    glClear(GL_DEPTH_BUFFER_BIT);
    if (shadowed_columns > 0) {
      glEnable(GL_SCISSOR_TEST);
      glScissor(0, 0, shadowed_columns, size);
      glClearDepthf(0.0f);
      glClear(GL_DEPTH_BUFFER_BIT);
      glDisable(GL_SCISSOR_TEST);
      glClearDepthf(1.0f);
    }
    return shadow;
  }

  // Key (shadow caster) + a fill light + sky/ground ambient.
  Lighting lighting(const DepthTarget* shadow) const {
    Lighting l;
    l.count = 2;
    l.direction[0] = glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f));
    l.radiance[0] = glm::vec3(1.0f, 0.8f, 0.6f);
    l.direction[1] = glm::normalize(glm::vec3(-0.5f, 0.4f, 0.8f));
    l.radiance[1] = glm::vec3(0.15f, 0.2f, 0.3f);
    l.shadow_light = 0;
    l.shadow_map = shadow;
    l.ambient.sky_irradiance = glm::vec3(0.05f, 0.06f, 0.08f);
    l.ambient.ground_irradiance = glm::vec3(0.02f, 0.015f, 0.01f);
    l.ambient.up = glm::vec3(0.0f, 1.0f, 0.0f);
    return l;
  }

  // The plane's irradiance (normal +z, no normal map) with the key's visibility `key_visible`.
  static glm::vec3 planeIrradiance(const Lighting& l, float key_visible) {
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    glm::vec3 e = l.ambient.irradiance(n);
    for (int i = 0; i < l.count; ++i) {
      const float visibility = i == l.shadow_light ? key_visible : 1.0f;
      e += l.radiance[i] * visibility * std::max(glm::dot(n, l.direction[i]), 0.0f);
    }
    return e;
  }

  // A stage texture of `allocated` texels used over its lower-left `used` texels (uv_scale
  // used / allocated): `value` there with coverage 1, black with coverage 0 outside, so a
  // lookup that ignored the uv scale would read black.
  static std::unique_ptr<RenderTarget> stageTexture(int allocated, int used, glm::vec3 value) {
    auto target = std::make_unique<RenderTarget>(allocated, allocated, formats::kRgba16f,
                                                 DepthAttachment::kNone, "test stage");
    std::vector<float> texels(static_cast<std::size_t>(allocated) * allocated * 4, 0.0f);
    for (int y = 0; y < used; ++y) {
      for (int x = 0; x < used; ++x) {
        float* t = &texels[(static_cast<std::size_t>(y) * allocated + x) * 4];
        t[0] = value.r;
        t[1] = value.g;
        t[2] = value.b;
        t[3] = 1.0f;
      }
    }
    target->uploadRgbaFloat(texels);
    return target;
  }

  // A 64^2 light map of the key alone (direction (0, -0.35, 1), radiance 40) with its left half
  // (u < 0.5) holding `left_visibility` of it.
  static std::unique_ptr<RenderTarget> lightMapWithLeftVisibility(float left_visibility) {
    constexpr int kSize = 64;
    const float key = 40.0f * glm::normalize(glm::vec3(0.0f, -0.35f, 1.0f)).z;
    auto target = std::make_unique<RenderTarget>(kSize, kSize, formats::kRgba16f,
                                                 DepthAttachment::kNone, "test light map");
    std::vector<float> texels(kSize * kSize * 4);
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        float* t = &texels[(y * kSize + x) * 4];
        t[0] = t[1] = t[2] = key * (x < kSize / 2 ? left_visibility : 1.0f);
        t[3] = 1.0f;
      }
    }
    target->uploadRgbaFloat(texels);
    return target;
  }

  // The final image, linear RGBA floats (GL's bottom-up rows).
  std::vector<float> render(const Lighting& l, FinalInputs inputs) {
    const TextureFormat& format =
        caps().float_render_targets ? formats::kRgba32f : formats::kRgba16f;
    RenderTarget target(kImage, kImage, format, DepthAttachment::kRenderbuffer24, "image");
    if (!pass_) pass_ = std::make_unique<FinalPass>();
    inputs.camera_position_head = kEye;
    inputs.background = glm::vec3(0.0f);
    inputs.linear_output = true;
    pass_->run(target, {draw_}, l, inputs);
    return target.readRgbaFloat();
  }

  // Where the camera ray through pixel (x, y) meets the plane z = 0.
  static glm::vec3 surfacePoint(int x, int y) {
    const float t = std::tan(glm::radians(kHalfFovDeg));
    const glm::vec2 ndc((x + 0.5f) / kImage * 2 - 1, (y + 0.5f) / kImage * 2 - 1);
    const glm::vec3 dir = glm::normalize(glm::vec3(ndc * t, -1.0f));
    return kEye + (kEye.z / -dir.z) * dir;
  }
  static glm::vec2 uvOf(const glm::vec3& p) {
    return glm::vec2(p.x, p.y) / kSide + glm::vec2(0.5f);
  }
  // Pixels whose surface point lies on the plane at least `margin` (uv) inside its border.
  template <typename F>
  static int forEachPlanePixel(float margin, F&& f) {
    int count = 0;
    for (int y = 0; y < kImage; ++y) {
      for (int x = 0; x < kImage; ++x) {
        const glm::vec2 uv = uvOf(surfacePoint(x, y));
        if (uv.x < margin || uv.x > 1 - margin || uv.y < margin || uv.y > 1 - margin) continue;
        f(x, y, uv);
        ++count;
      }
    }
    return count;
  }

  const glm::vec3 kAlbedo{0.6f, 0.45f, 0.35f};
  std::unique_ptr<MeshBuffer> quad_;
  MeshDraw draw_;
  std::unique_ptr<FinalPass> pass_;
};

TEST(FoldedShadowTaps, MeanZeroAndUnitVarianceAlongEveryDirection) {
  const auto taps = foldedShadowTapOffsets();
  for (float degrees : {0.0f, 17.0f, 45.0f, 90.0f, 133.0f}) {
    const glm::vec2 axis(std::cos(glm::radians(degrees)), std::sin(glm::radians(degrees)));
    double mean = 0.0, second_moment = 0.0;
    for (const glm::vec2& tap : taps) {
      const double along = glm::dot(tap, axis);
      mean += along / taps.size();
      second_moment += along * along / taps.size();
    }
    EXPECT_NEAR(mean, 0.0, 1e-6) << degrees;
    EXPECT_NEAR(second_moment, 1.0, 1e-6) << degrees;
  }
  // The staircase a straight edge sees through the taps (each a PCF ramp) against the step
  // through the Gaussian of variance sigma^2 + 1/12: along the texel axes and diagonals, and
  // in the worst of every direction 3 degrees apart (final_pass.hpp states both).
  const float sigmas[] = {0.5f, 1.0f, 2.0f, 4.0f};
  const float axis_bounds[] = {0.03f, 0.03f, 0.05f, 0.075f};
  const float worst_bounds[] = {0.03f, 0.06f, 0.10f, 0.12f};
  for (int i = 0; i < 4; ++i) {
    float worst = 0.0f;
    for (int degrees = 0; degrees < 180; degrees += 3) {
      const float a = glm::radians(float(degrees));
      const float deviation = staircaseVsGaussian(sigmas[i], glm::vec2(std::cos(a), std::sin(a)));
      if (degrees % 45 == 0) {
        EXPECT_LT(deviation, axis_bounds[i]) << sigmas[i] << ", " << degrees;
      }
      worst = std::max(worst, deviation);
    }
    EXPECT_LT(worst, worst_bounds[i]) << sigmas[i] << " texels";
  }
}

TEST_F(FinalPerPixelTest, ConstantIrradianceIsReproducedHoweverTheWeightsAreShared) {
  const auto shadow = shadowMap(64, 0);  // nothing in shadow
  const Lighting l = lighting(shadow.get());
  const glm::vec3 e = planeIrradiance(l, 1.0f);
  constexpr float kDecode = 2.0f;  // stages store E / 2
  // Three levels as the renderer holds them: allocated at 64, 32, 16, used over 48, 24, 12.
  const auto level0 = stageTexture(64, 48, e / kDecode);
  const auto level1 = stageTexture(32, 24, e / kDecode);
  const auto level2 = stageTexture(16, 12, e / kDecode);
  auto stages = [&](glm::vec3 w0, glm::vec3 w1, glm::vec3 w2) {
    return std::vector<TextureStage>{{&level0->texture(), glm::vec2(0.75f), w0},
                                     {&level1->texture(), glm::vec2(0.75f), w1},
                                     {&level2->texture(), glm::vec2(0.75f), w2}};
  };
  struct Split {
    const char* name;
    PerPixelDiffuse per_pixel;
  };
  const std::vector<Split> splits = {
      {"all sharp", {glm::vec3(1.0f), glm::vec3(0.0f), 0.0f, {}}},
      {"all folded", {glm::vec3(0.0f), glm::vec3(1.0f), 2.0f, {}}},
      {"all in texture stages",
       {glm::vec3(0.0f), glm::vec3(0.0f), 0.0f,
        stages(glm::vec3(0.5f, 0.2f, 0.1f), glm::vec3(0.3f, 0.3f, 0.3f),
               glm::vec3(0.2f, 0.5f, 0.6f))}},
      {"shared, as the three-pass fit",
       {glm::vec3(0.23f, 0.45f, 0.65f), glm::vec3(0.1f, 0.05f, 0.0f), 1.5f,
        stages(glm::vec3(0.2f, 0.2f, 0.15f), glm::vec3(0.2f, 0.2f, 0.1f),
               glm::vec3(0.27f, 0.1f, 0.1f))}},
  };
  for (const Split& split : splits) {
    FinalInputs inputs;
    inputs.light_map_decode = kDecode;
    inputs.per_pixel = split.per_pixel;
    inputs.diffuse_only = true;
    const auto image = render(l, inputs);
    // Half floats keep 11 significant bits (stages stored in RGBA16F, a relative 2^-11 each),
    // and the weights' float sum: 1e-3 relative covers both.
    const int checked = forEachPlanePixel(0.02f, [&](int x, int y, glm::vec2) {
      const float* p = test::texel(image, kImage, x, y);
      for (int c = 0; c < 3; ++c) {
        const float expected = kAlbedo[c] * e[c];
        ASSERT_NEAR(p[c], expected, 1e-3f * expected + 1e-5f)
            << split.name << ", pixel " << x << "," << y << " channel " << c;
      }
    });
    EXPECT_GT(checked, kImage * kImage / 2) << split.name;
    // Outside the plane: the background.
    EXPECT_EQ(test::texel(image, kImage, 0, 0)[1], 0.0f) << split.name;
  }
}

TEST_F(FinalPerPixelTest, StageZeroPerPixelIsWhatTheIrradiancePassStores) {
  constexpr int kShadow = 64;
  constexpr int kLightMap = 128;
  const auto shadow = shadowMap(kShadow, kShadow / 2);  // x < 0 in shadow
  const Lighting l = lighting(shadow.get());
  // A smoothly varying normal map, so the irradiance varies over the plane; half float, so
  // its own steps (8 bits would be 2/255) do not dominate the comparison below.
  constexpr int kNormalMap = 16;
  std::vector<float> normals(kNormalMap * kNormalMap * 4);
  for (int y = 0; y < kNormalMap; ++y) {
    for (int x = 0; x < kNormalMap; ++x) {
      const float u = (x + 0.5f) / kNormalMap, v = (y + 0.5f) / kNormalMap;
      const glm::vec3 n = glm::normalize(
          glm::vec3(0.3f * std::sin(3.14159265f * u), 0.3f * std::cos(3.14159265f * v), 1.0f));
      float* t = &normals[(y * kNormalMap + x) * 4];
      for (int c = 0; c < 3; ++c) t[c] = n[c] * 0.5f + 0.5f;
      t[3] = 1.0f;
    }
  }
  const RenderTarget normal_map(kNormalMap, kNormalMap, formats::kRgba16f, DepthAttachment::kNone,
                                "test normal map");
  normal_map.uploadRgbaFloat(normals);
  draw_.material.normal_map = &normal_map.texture();
  draw_.material.base_color = glm::vec4(1.0f);

  RenderTarget light_map(kLightMap, kLightMap, formats::kRgba16f, DepthAttachment::kNone, "lm");
  IrradiancePass(true).run(light_map, {draw_}, l, 1.0f);
  const auto stored = light_map.readRgbaFloat();
  // The stored value at uv, bilinearly, as the old final pass read it.
  auto storedAt = [&](glm::vec2 uv, int c) {
    const glm::vec2 t = uv * float(kLightMap) - 0.5f;
    const int x0 = std::clamp(int(std::floor(t.x)), 0, kLightMap - 2);
    const int y0 = std::clamp(int(std::floor(t.y)), 0, kLightMap - 2);
    const float fx = std::clamp(t.x - x0, 0.0f, 1.0f), fy = std::clamp(t.y - y0, 0.0f, 1.0f);
    auto at = [&](int x, int y) { return test::texel(stored, kLightMap, x, y)[c]; };
    return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) +
           (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
  };

  FinalInputs inputs;
  inputs.per_pixel = PerPixelDiffuse{glm::vec3(1.0f), glm::vec3(0.0f), 0.0f, {}};
  inputs.diffuse_only = true;
  const auto image = render(l, inputs);
  int shadowed = 0, lit = 0;
  // Away from the edge by the PCF's ramp (half a shadow texel), the normal offset's none, and
  // the light map's bilinear reach (one texel), with two texels to spare.
  const float edge_margin_uv = 2.0f / kShadow + 1.0f / kLightMap;
  forEachPlanePixel(2.0f / kLightMap, [&](int x, int y, glm::vec2 uv) {
    if (std::abs(uv.x - 0.5f) < edge_margin_uv) return;
    (uv.x < 0.5f ? shadowed : lit)++;
    const float* p = test::texel(image, kImage, x, y);
    for (int c = 0; c < 3; ++c) {
      const float expected = storedAt(uv, c);
      // The light map's half float (2^-11 relative) and its bilinear reconstruction (h = 1/128)
      // of an irradiance whose bilinear normal map changes slope every 1/16 of uv, by up to
      // 0.3 pi^2 / 16 ~ 0.19 in each of the normal's x and y: ~0.1 in E with this key, so the
      // light map is off by at most 0.1 * h / 4 ~ 2e-4 between its texels.
      ASSERT_NEAR(p[c], expected, 1e-3f * expected + 2e-4f)
          << "pixel " << x << "," << y << " uv " << uv.x << "," << uv.y << " channel " << c;
    }
  });
  EXPECT_GT(shadowed, 1000);
  EXPECT_GT(lit, 1000);
}

TEST_F(FinalPerPixelTest, FoldedShadowEdgeIsTheStepThroughAGaussianOfSigmaSquaredPlusThePcfs) {
  constexpr int kShadow = 32;  // 6.25 mm texels: the image resolves a few pixels per texel
  const auto shadow = shadowMap(kShadow, kShadow / 2);
  Lighting l;
  l.count = 1;
  l.direction[0] = glm::vec3(0.0f, 0.0f, 1.0f);
  l.radiance[0] = glm::vec3(1.0f);
  l.shadow_light = 0;
  l.shadow_map = shadow.get();
  draw_.material.base_color = glm::vec4(1.0f);
  for (float sigma : {1.0f, 2.0f}) {
    FinalInputs inputs;
    inputs.per_pixel = PerPixelDiffuse{glm::vec3(0.0f), glm::vec3(1.0f), sigma, {}};
    inputs.diffuse_only = true;
    const auto image = render(l, inputs);
    auto model = [&](float t) { return foldedStaircase(t, sigma, glm::vec2(1.0f, 0.0f)); };
    const float sd = std::sqrt(sigma * sigma + 1.0f / 12.0f);
    // How far the 12 taps' staircase departs from the Gaussian at this sigma: the tolerance
    // against the Gaussian is that plus the render's own (below).
    const float model_vs_gaussian = staircaseVsGaussian(sigma, glm::vec2(1.0f, 0.0f));
    EXPECT_LT(model_vs_gaussian, 0.06f) << "sigma " << sigma;
    // The render against the model: float maths, and the PCF's bilinear weights, whose
    // precision GL leaves to the driver (8 bits is common: 1/256; llvmpipe is within 1e-3).
    constexpr float kRenderTolerance = 1.0f / 256.0f;
    // Variance of the rendered profile from its differences along rows, in texels^2.
    double mass = 0.0, moment = 0.0;
    int checked = 0;
    for (int y = kImage / 2 - 8; y < kImage / 2 + 8; ++y) {
      float previous_value = -1.0f, previous_t = 0.0f;
      for (int x = 0; x < kImage; ++x) {
        const glm::vec2 uv = uvOf(surfacePoint(x, y));
        if (uv.x < 0.02f || uv.x > 0.98f) continue;
        const float t = (uv.x - 0.5f) * kShadow;  // shadow texels past the edge
        // Taps that leave the shadow map read "lit" (nothing known to occlude): keep them all
        // inside (the outer ring is at 2.0 sigma, plus the PCF's half texel).
        if (std::abs(t) > kShadow / 2 - 2.0f * sigma - 1.0f) continue;
        const float value = test::texel(image, kImage, x, y)[1];
        ASSERT_NEAR(value, model(t), kRenderTolerance)
            << "sigma " << sigma << ", pixel " << x << "," << y << " at " << t << " texels";
        ASSERT_NEAR(value, gaussianCdf(t, sd), model_vs_gaussian + kRenderTolerance)
            << "sigma " << sigma << ", pixel " << x << "," << y << " at " << t << " texels";
        if (previous_value >= 0.0f) {
          const double step = value - previous_value, mid = 0.5 * (t + previous_t);
          mass += step;
          moment += step * mid * mid;
        }
        previous_value = value;
        previous_t = t;
        ++checked;
      }
    }
    EXPECT_GT(checked, 16 * kImage / 2);
    // Pixels are ~0.35 texel apart: the midpoint rule's own error is ~h^2/12 = 0.01 texel^2.
    EXPECT_NEAR(moment / mass, sd * sd, 0.02 + 0.02 * sd * sd) << "sigma " << sigma;
  }
}

// Specular only (black albedo): the key light in the y-z plane, bright so the lobe is large.
class FinalSpecularShadowTest : public FinalPerPixelTest {
 protected:
  static constexpr float kRadiance = 40.0f;
  static constexpr float kRoughness = 0.3f;
  static constexpr float kRho = 0.18f;
  const glm::vec3 key_ = glm::normalize(glm::vec3(0.0f, -0.35f, 1.0f));

  // CPU version of final.frag's kelemenSzirmayKalos on the plane (normal +z).
  float specular(glm::vec3 p) const {
    const glm::vec3 n(0, 0, 1), v = glm::normalize(kEye - p), l = key_;
    const float n_dot_l = glm::dot(n, l);
    if (n_dot_l <= 0.0f) return 0.0f;
    const glm::vec3 h = l + v, hu = glm::normalize(h);
    const float c = glm::dot(n, hu), m2 = kRoughness * kRoughness;
    const float beckmann =
        std::exp((c * c - 1.0f) / (c * c * m2)) / (3.14159265f * m2 * c * c * c * c);
    const float fresnel = 0.028f + 0.972f * std::pow(1.0f - glm::dot(v, hu), 5.0f);
    return kRadiance * n_dot_l * kRho * beckmann * fresnel / glm::dot(h, h);
  }

  // The image's key specular over the plane, checked against `visibility_left` times the lobe
  // where uv.x < 0.5 (the shadow's side) and the whole lobe where uv.x > 0.5.
  void expectSpecular(const Lighting& l, FinalInputs inputs, float visibility_left,
                      const char* what) {
    draw_.material.base_color = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    draw_.material.roughness = kRoughness;
    draw_.material.specular_intensity = kRho;
    const auto image = render(l, inputs);
    int left = 0, right = 0;
    forEachPlanePixel(0.02f, [&](int x, int y, glm::vec2 uv) {
      // Clear of the PCF ramp (half a 1/64 texel) and the light map's bilinear reach.
      if (std::abs(uv.x - 0.5f) < 2.0f / 64) return;
      const float lobe = specular(surfacePoint(x, y));
      const float expected = (uv.x < 0.5f ? visibility_left : 1.0f) * lobe;
      // Float target; the GPU's exp/pow and the half-float light map: 1% of the lobe.
      ASSERT_NEAR(test::texel(image, kImage, x, y)[1], expected, 0.01f * lobe + 1e-4f)
          << what << ", pixel " << x << "," << y;
      (uv.x < 0.5f ? left : right)++;
    });
    EXPECT_GT(left, 1000) << what;
    EXPECT_GT(right, 1000) << what;
  }

  Lighting keyOnly(const DepthTarget* shadow) const {
    Lighting l;
    l.count = 1;
    l.direction[0] = key_;
    l.radiance[0] = glm::vec3(kRadiance);
    l.shadow_light = 0;
    l.shadow_map = shadow;
    return l;
  }
};

TEST_F(FinalSpecularShadowTest, PerPixelShadowLeavesNoKeySpecularInTheShadow) {
  const auto shadow = shadowMap(64, 32);
  FinalInputs inputs;
  inputs.per_pixel = PerPixelDiffuse{glm::vec3(1.0f), glm::vec3(0.0f), 0.0f, {}};
  inputs.specular_shadow_per_pixel = true;
  expectSpecular(keyOnly(shadow.get()), inputs, 0.0f, "per-pixel diffuse, per-pixel shadow");
  // The old light-map path with a shadow map this frame: the shadow, not the light map's 1/4.
  const auto light_map = lightMapWithLeftVisibility(0.25f);
  FinalInputs old_path;
  old_path.light_map = &light_map->texture();
  old_path.specular_shadow_per_pixel = true;
  expectSpecular(keyOnly(shadow.get()), old_path, 0.0f, "light map, per-pixel shadow");
}

TEST_F(FinalSpecularShadowTest, LuminanceModeIsTheShareOfTheUnshadowedIrradianceTheDiffuseHas) {
  const auto shadow = shadowMap(64, 32);
  const Lighting l = keyOnly(shadow.get());
  // Per pixel: half the diffuse from the sharp term (no key light in the shadow), half from a
  // stage holding the unshadowed irradiance: the key keeps 0.5 of its light in the shadow.
  const auto stage = stageTexture(32, 32, glm::vec3(kRadiance * key_.z));
  FinalInputs inputs;
  inputs.per_pixel = PerPixelDiffuse{glm::vec3(0.5f),
                                     glm::vec3(0.0f),
                                     0.0f,
                                     {{&stage->texture(), glm::vec2(1.0f), glm::vec3(0.5f)}}};
  inputs.specular_shadow_per_pixel = false;
  expectSpecular(l, inputs, 0.5f, "per-pixel diffuse, luminance");
  // The old path: the light map's own ratio.
  for (float visibility : {0.0f, 0.25f, 0.6f}) {
    const auto light_map = lightMapWithLeftVisibility(visibility);
    FinalInputs old_path;
    old_path.light_map = &light_map->texture();
    expectSpecular(l, old_path, visibility, "light map, luminance");
  }
}

}  // namespace
}  // namespace skin
