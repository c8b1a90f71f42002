// Whole frames of the default head: finite, shadowed where the nose and ears block the key
// light, softened by the blur, and holding no more GL objects after a frame than before.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>

#include <cmath>

#include "base/image_io.hpp"
#include "gl/objects.hpp"
#include "gl_test_env.hpp"
#include "head_regions.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kLightMap = 256;

RenderSettings smallSettings(int blur_passes) {
  RenderSettings s;
  s.width = 200;
  s.height = 120;
  s.light_map_size = kLightMap;
  s.blur_passes = blur_passes;
  s.shadow_map_size = 1024;
  s.cull = false;  // these tests read whole light maps, including texels the camera cannot see
  return s;
}

class WholeFrameTest : public test::GlTest {
 protected:
  // The key light alone, shadowed or not: where the two light maps differ is its shadow.
  std::vector<float> keyLightMap(bool shadow, int blur_passes) {
    Scene scene = makeDefaultHeadScene({32, 128, 64, false});
    DirectionalLight key = scene.lights[0];
    key.casts_shadow = shadow;
    scene.lights = {key};
    scene.ambient = {};
    Renderer renderer(caps(), scene, smallSettings(blur_passes));
    renderer.renderFrame();
    return renderer.lightMapLinear();
  }
  // Texels of the skull in `region` where the shadowed key light is < 30% of the unshadowed one.
  static int shadowedTexels(const std::vector<float>& shadowed, const std::vector<float>& open,
                            const std::function<bool(const test::HeadTexel&)>& region,
                            float min_lit) {
    int count = 0;
    for (int y = 0; y < kLightMap; ++y) {
      for (int x = 0; x < kLightMap; ++x) {
        const test::HeadTexel t = test::headTexel(x, y, kLightMap);
        if (!t.on_skin || !region(t)) continue;
        const float lit = test::texel(open, kLightMap, x, y)[1];
        const float dim = test::texel(shadowed, kLightMap, x, y)[1];
        if (lit > min_lit && dim < 0.3f * lit) ++count;
      }
    }
    return count;
  }
};

TEST_F(WholeFrameTest, DefaultHeadIsFiniteAndFillsTheFrame) {
  Renderer renderer(caps(), makeDefaultHeadScene(), smallSettings(4));
  renderer.renderFrame();
  for (float v : renderer.lightMapLinear()) ASSERT_TRUE(std::isfinite(v));
  const auto image = renderer.finalImageRgba8();
  int head = 0;
  for (std::size_t i = 0; i < image.size(); i += 4) {
    if (image[i] > 40) ++head;  // the background is sRGB ~0.15*255 = 38 at most
  }
  EXPECT_GT(head, 200 * 120 / 8);
  EXPECT_LT(head, 200 * 120 / 2);
}

// The default render as users get it: the light map's charts (dilation ring included) cover
// at least three quarters of it at the medium preset's 1024², and the final image is
// multisampled where the context offers 4 samples (llvmpipe does, on EGL and OSMesa alike).
TEST_F(WholeFrameTest, DefaultHeadFillsTheLightMapAndIsMultisampled) {
  RenderSettings s = smallSettings(2);
  s.light_map_size = 1024;
  s.msaa_samples = 4;
  Renderer renderer(caps(), makeDefaultHeadScene(), s);
  renderer.renderFrame();
  ASSERT_TRUE(renderer.chartFill());
  EXPECT_GE(*renderer.chartFill(), 0.75);
  EXPECT_LE(*renderer.chartFill(), 1.0);
  const bool four = std::find(caps().rgba8_sample_counts.begin(), caps().rgba8_sample_counts.end(),
                              4) != caps().rgba8_sample_counts.end();
  if (four) {
    EXPECT_EQ(renderer.msaaSamples(), 4);
  } else {
    EXPECT_EQ(renderer.msaaSamples(), 1);
  }
  if (std::getenv("CI")) {
    EXPECT_TRUE(four) << "CI's llvmpipe offers 4x MSAA on both platforms";
  }
}

TEST_F(WholeFrameTest, NoseShadowsTheFaceAndEarShadowsTheSideOfTheHead) {
  const auto shadowed = keyLightMap(true, 0);
  const auto open = keyLightMap(false, 0);
  // The key light comes from the upper left front (azimuth -38 degrees, elevation 27): the nose
  // shades the face to its lower right, the lids and the brow shade the eyes' corners; the
  // left ear (-X) shades the scalp just behind it, where the light is already grazing, before
  // the scalp's own slope turns away from the light. Regions by where they are on the skin:
  // the face within 40 degrees of the midline, the scalp 100..140 degrees round to the left.
  auto face = [](const test::HeadTexel& t) {
    return std::abs(t.azimuth_deg) < 40.0f && t.elevation_deg > -45.0f && t.elevation_deg < 20.0f;
  };
  auto behind_left_ear = [](const test::HeadTexel& t) {
    return t.azimuth_deg < -100.0f && t.azimuth_deg > -140.0f && std::abs(t.elevation_deg) < 25.0f;
  };
  auto crown = [](const test::HeadTexel& t) { return t.elevation_deg > 60.0f; };
  EXPECT_GT(shadowedTexels(shadowed, open, face, 0.3f), 40);
  EXPECT_GT(shadowedTexels(shadowed, open, behind_left_ear, 0.1f), 15);
  // Away from the nose and ears (the crown) nothing casts.
  EXPECT_EQ(shadowedTexels(shadowed, open, crown, 0.3f), 0);
}

TEST_F(WholeFrameTest, BlurSoftensTheShadowEdge) {
  // Count texels in the penumbra (between 20% and 80% of the lit value) on the face chart.
  auto penumbra = [&](const std::vector<float>& shadowed, const std::vector<float>& open) {
    const ChartRect chart = defaultHeadChart(HeadChart::kFace);
    int count = 0;
    for (int y = 0; y < kLightMap; ++y) {
      for (int x = 0; x < kLightMap; ++x) {
        const glm::vec2 st =
            (glm::vec2(x + 0.5f, y + 0.5f) / float(kLightMap) - chart.origin) / chart.size;
        if (st.x < 0.05f || st.y < 0.05f || st.x > 0.95f || st.y > 0.95f) continue;
        const float lit = test::texel(open, kLightMap, x, y)[0];
        const float v = test::texel(shadowed, kLightMap, x, y)[0];
        if (lit > 0.3f && v > 0.2f * lit && v < 0.8f * lit) ++count;
      }
    }
    return count;
  };
  const int hard = penumbra(keyLightMap(true, 0), keyLightMap(false, 0));
  const int soft = penumbra(keyLightMap(true, 4), keyLightMap(false, 4));
  EXPECT_GT(soft, hard + hard / 4) << "hard " << hard << " soft " << soft;
}

TEST_F(WholeFrameTest, FramesHoldNoExtraGlObjects) {
  const int before = liveGlObjects();
  {
    Renderer renderer(caps(), makeDefaultHeadScene({16, 64, 32}), smallSettings(2));
    renderer.renderFrame();
    const int after_first = liveGlObjects();
    for (int i = 0; i < 4; ++i) renderer.renderFrame();
    EXPECT_EQ(liveGlObjects(), after_first);
    const std::size_t bytes = renderer.renderTargetBytes();
    renderer.renderFrame();
    EXPECT_EQ(renderer.renderTargetBytes(), bytes);
  }
  EXPECT_EQ(liveGlObjects(), before);
}

TEST_F(WholeFrameTest, BlitOfTheFinalImageEqualsItsReadBack) {
  // What a display gets (a GPU blit into its framebuffer) is the image the PNG gets.
  Renderer renderer(caps(), makeDefaultHeadScene({16, 64, 32, true}), smallSettings(1));
  renderer.renderFrame();
  const std::vector<std::uint8_t> read_back = renderer.finalImageRgba8();
  RenderTarget screen(200, 120, formats::kRgba8, DepthAttachment::kNone, "test screen");
  renderer.blitFinalImage(screen.framebuffer(), 200, 120);
  // readRgba8 is bottom-up; the read-back is top-down.
  const std::vector<std::uint8_t> blitted = flipRows(screen.readRgba8(), 200, 120, 4);
  EXPECT_EQ(blitted, read_back);
  // Scaled to a display twice the size: the same picture, so the same mean colour.
  RenderTarget big(400, 240, formats::kRgba8, DepthAttachment::kNone, "test display");
  renderer.blitFinalImage(big.framebuffer(), 400, 240);
  const std::vector<std::uint8_t> scaled = big.readRgba8();
  for (int c = 0; c < 3; ++c) {
    double a = 0.0, b = 0.0;
    for (std::size_t i = c; i < read_back.size(); i += 4) a += read_back[i];
    for (std::size_t i = c; i < scaled.size(); i += 4) b += scaled[i];
    EXPECT_NEAR(b / (scaled.size() / 4), a / (read_back.size() / 4), 1.0) << c;
  }
}

TEST_F(WholeFrameTest, PlainTechniqueNeedsNoLightMap) {
  RenderSettings s = smallSettings(4);
  s.technique = Technique::kPlain;
  Renderer renderer(caps(), makeDefaultHeadScene({16, 64, 32, false}), s);
  const FrameStats stats = renderer.renderFrame();
  ASSERT_EQ(stats.passes.size(), 2u);
  EXPECT_EQ(stats.passes[0].pass, "shadow");
  EXPECT_EQ(stats.passes[1].pass, "final");
  EXPECT_TRUE(renderer.lightMapLinear().empty());
}

TEST_F(WholeFrameTest, PreintegratedScattersRedPastTheTerminatorWithoutALightMap) {
  RenderSettings s = smallSettings(4);
  s.technique = Technique::kPlain;
  Renderer plain(caps(), makeDefaultHeadScene({24, 128, 64, false}), s);
  s.technique = Technique::kPreintegrated;
  Renderer pre(caps(), makeDefaultHeadScene({24, 128, 64, false}), s);
  const FrameStats stats = pre.renderFrame();
  plain.renderFrame();
  for (const auto& p : stats.passes) EXPECT_TRUE(p.pass == "shadow" || p.pass == "final") << p.pass;
  EXPECT_TRUE(pre.lightMapLinear().empty());
  const auto a = plain.finalImageRgba8();
  const auto b = pre.finalImageRgba8();
  // The ring integral returns light past N.L = 0, more for red than for blue (the profile's
  // red is widest): the red excess sits where plain is dark. Counted where plain is dark
  // (red below a quarter): on the lit side the integral takes light away where the surface is
  // curved (nose, lids, lips, the rims of the thin ears), which a whole-image sum would mix in.
  double red_gain = 0, blue_gain = 0;
  int dark = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) {
    if (a[i] >= 64) continue;
    ++dark;
    red_gain += b[i] - a[i];
    blue_gain += b[i + 2] - a[i + 2];
  }
  ASSERT_GT(dark, 100);
  EXPECT_GT(red_gain, 0.0);
  EXPECT_GT(red_gain, blue_gain);
}

TEST_F(WholeFrameTest, Rgba8LightMapGivesNearlyTheSameImage) {
  RenderSettings s = smallSettings(2);
  Renderer half(caps(), makeDefaultHeadScene({16, 64, 32}), s);
  s.light_map_format = LightMapFormatPreference::kRgba8;
  Renderer bytes(caps(), makeDefaultHeadScene({16, 64, 32}), s);
  EXPECT_STREQ(bytes.lightMapFormat().name, "RGBA8");
  half.renderFrame();
  bytes.renderFrame();
  const auto a = half.finalImageRgba8();
  const auto b = bytes.finalImageRgba8();
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(a[i] - b[i]);
  EXPECT_LT(sum / a.size(), 1.5);  // mean difference under 1.5 of 255
}

}  // namespace
}  // namespace skin
