// Numerical stability at the extremes: every case renders whole frames and checks
// that the light map holds no NaN or Inf, that the final image is sane (opaque, background
// where nothing is drawn), and the property the extreme is about.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <set>

#include "fp16_blur_model.hpp"
#include "gl_test_env.hpp"
#include "head_regions.hpp"
#include "passes/poisson_blur_pass.hpp"
#include "passes/stretch_map_pass.hpp"
#include "render/camera_rig.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

RenderSettings smallSettings(int light_map = 64, int blur_passes = 2) {
  RenderSettings s;
  s.width = kWidth;
  s.height = kHeight;
  s.light_map_size = light_map;
  s.blur_passes = blur_passes;
  s.shadow_map_size = 256;
  s.cull = false;  // most cases read whole light maps, texels the camera cannot see included
  return s;
}

Scene smallHead() {
  return makeDefaultHeadScene({12, 64, 32, false});
}

// A `side`-metre quad facing +z (UVs 0..1), lit by one light, seen head-on from `side` * 4.
Scene quadScene(float side, const DirectionalLight& light) {
  Scene scene;
  scene.name = "quad";
  scene.objects.push_back(test::skinObject(test::makeQuad(side, 0.0f)));
  scene.lights = {light};
  scene.camera.position = {0.0f, 0.0f, 4.0f * side};
  scene.camera.near_m = side;
  scene.camera.far_m = 10.0f * side;
  return scene;
}

struct Frame {
  std::vector<float> light_map;
  std::vector<std::uint8_t> image;
  int size = 0;  // light-map side
};

Frame render(const GlCapabilities& caps, const Scene& scene, const RenderSettings& settings) {
  Renderer r(caps, scene, settings);
  r.renderFrame();
  return {r.lightMapLinear(), r.finalImageRgba8(), settings.light_map_size};
}

::testing::AssertionResult allFinite(const std::vector<float>& v) {
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      if (bad++ == 0) first = i;
    }
  }
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << bad << " of " << v.size() << " light-map values are "
                                       << "NaN/Inf; the first at texel " << first / 4 << " channel "
                                       << first % 4 << " = " << v[first];
}

std::array<std::uint8_t, 4> pixel(const std::vector<std::uint8_t>& image, int x, int y,
                                  int width = kWidth) {
  const std::uint8_t* p = &image[(static_cast<std::size_t>(y) * width + x) * 4];
  return {p[0], p[1], p[2], p[3]};
}

// The final image is opaque everywhere and its corners show the background (sRGB of the
// final pass's dark blue-grey, each channel under 50); returns how many pixels differ from it.
int backgroundDiffering(const std::vector<std::uint8_t>& image, int width = kWidth) {
  const auto bg = pixel(image, 0, 0, width);
  int differing = 0;
  for (std::size_t i = 0; i < image.size(); i += 4) {
    if (image[i] != bg[0] || image[i + 1] != bg[1] || image[i + 2] != bg[2]) ++differing;
  }
  return differing;
}

::testing::AssertionResult saneImage(const std::vector<std::uint8_t>& image, bool corners = true,
                                     int width = kWidth, int height = kHeight) {
  if (image.size() != static_cast<std::size_t>(width) * height * 4)
    return ::testing::AssertionFailure() << "image has " << image.size() << " bytes";
  for (std::size_t i = 3; i < image.size(); i += 4) {
    if (image[i] != 255) return ::testing::AssertionFailure() << "pixel " << i / 4 << " alpha";
  }
  if (corners) {
    const auto bg = pixel(image, 0, 0, width);
    for (auto c : {pixel(image, width - 1, 0, width), pixel(image, 0, height - 1, width),
                   pixel(image, width - 1, height - 1, width)}) {
      if (c != bg) return ::testing::AssertionFailure() << "corners differ: not background";
    }
    if (bg[0] > 50 || bg[1] > 50 || bg[2] > 50)
      return ::testing::AssertionFailure() << "background " << int(bg[0]) << " is not dark";
  }
  return ::testing::AssertionSuccess();
}

// Per-channel statistics over the texels that pass `select` (default: covered, alpha > 0.5).
struct TexelStats {
  int count = 0;
  glm::dvec3 mean{0.0};
  glm::vec3 min{std::numeric_limits<float>::max()};
  glm::vec3 max{std::numeric_limits<float>::lowest()};
};
TexelStats stats(const Frame& f, const std::function<bool(int, int)>& select = {}) {
  TexelStats s;
  for (int y = 0; y < f.size; ++y) {
    for (int x = 0; x < f.size; ++x) {
      const float* t = test::texel(f.light_map, f.size, x, y);
      if (select ? !select(x, y) : !(t[3] > 0.5f)) continue;
      ++s.count;
      for (int c = 0; c < 3; ++c) {
        s.mean[c] += t[c];
        s.min[c] = std::min(s.min[c], t[c]);
        s.max[c] = std::max(s.max[c], t[c]);
      }
    }
  }
  if (s.count) s.mean /= s.count;
  return s;
}

// The blur and the dilation are convex combinations of covered texels: a blurred light map
// stays inside the per-channel range of the unblurred one.
::testing::AssertionResult withinRange(const Frame& blurred, const TexelStats& source,
                                       float tolerance) {
  const TexelStats b = stats(blurred);
  for (int c = 0; c < 3; ++c) {
    if (b.min[c] < source.min[c] - tolerance || b.max[c] > source.max[c] + tolerance) {
      return ::testing::AssertionFailure()
             << "channel " << c << " blurred range [" << b.min[c] << ", " << b.max[c]
             << "] leaves the irradiance range [" << source.min[c] << ", " << source.max[c] << "]";
    }
  }
  return ::testing::AssertionSuccess();
}

class ExtremesTest : public test::GlTest {};

// --- Light-map sizes --------------------------------------------------------------------

TEST_F(ExtremesTest, TinyLightMapsOfOneTwoAndSixteenTexels) {
  for (int size : {1, 2, 16}) {
    for (int passes : {0, 2}) {
      RenderSettings s = smallSettings(size, passes);
      s.cull = passes > 0;  // the cull mask and the dilation ring at one texel too
      const Frame f = render(caps(), smallHead(), s);
      ASSERT_EQ(f.light_map.size(), static_cast<std::size_t>(size) * size * 4);
      EXPECT_TRUE(allFinite(f.light_map)) << size;
      EXPECT_TRUE(saneImage(f.image)) << size;
      EXPECT_GT(backgroundDiffering(f.image), kWidth * kHeight / 20) << "the head is drawn";
      for (float v : f.light_map) EXPECT_GE(v, 0.0f);
    }
  }
}

TEST_F(ExtremesTest, LargeLightMapRendersAndOneBeyondTheLimitFailsNamingTheCall) {
  // 4096 on llvmpipe: 2 x 128 MiB of RGBA16F light maps plus the stretch map, a few seconds.
  const int size = std::min(4096, caps().max_texture_size);
  const auto start = std::chrono::steady_clock::now();
  const Frame f =
      render(caps(), quadScene(0.2f, test::light({0, 0, 1}, 1.0f)), smallSettings(size, 1));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[extremes] light map %d (GL_MAX_TEXTURE_SIZE %d): one frame in %.1f s\n", size,
              caps().max_texture_size, seconds);
  ASSERT_TRUE(allFinite(f.light_map));
  EXPECT_TRUE(saneImage(f.image, false));
  const TexelStats s = stats(f);
  EXPECT_EQ(s.count, size * size) << "UVs 0..1 cover every texel";
  EXPECT_NEAR(s.min.r, 1.0f, 1e-3f);
  EXPECT_NEAR(s.max.r, 1.0f, 1e-3f);

  // The largest size the context allows for one texture, per channel format, is
  // GL_MAX_TEXTURE_SIZE (16384 on llvmpipe: 2 GiB per RGBA16F light map, and the renderer's
  // CPU-side dilation-ring pass would need 5 GiB more, so it is not rendered here). One
  // beyond it must fail with an error naming the call and the error, not crash.
  const int beyond = caps().max_texture_size + 1;
  try {
    Renderer r(caps(), quadScene(0.2f, test::light({0, 0, 1}, 1.0f)), smallSettings(beyond, 1));
    ADD_FAILURE() << "a " << beyond << " light map was accepted";
  } catch (const GlError& e) {
    const std::string what = e.what();
    std::printf("[extremes] light map %d: %s\n", beyond, what.c_str());
    EXPECT_NE(what.find("glTexImage2D"), std::string::npos) << what;
    EXPECT_NE(what.find("light map"), std::string::npos) << what;
    EXPECT_TRUE(what.find("GL_INVALID_VALUE") != std::string::npos ||
                what.find("GL_OUT_OF_MEMORY") != std::string::npos)
        << what;
  }
}

// --- Blur passes --------------------------------------------------------------------------

// A 2 cm quad over 64 texels: 0.31 mm per texel, so one pass's disc (2.9 mm) is ~9 texels.
TEST_F(ExtremesTest, SixtyFourPassesKeepAConstantLightMapConstant) {
  for (auto format : {LightMapFormatPreference::kRgba16f, LightMapFormatPreference::kRgba8}) {
    const Scene scene = quadScene(0.02f, test::light({0, 0, 1}, 0.8f));
    RenderSettings s = smallSettings(64, 1);
    s.light_map_format = format;
    const Frame one = render(caps(), scene, s);
    s.blur_passes = 64;
    const Frame many = render(caps(), scene, s);
    s.blur_passes = 0;
    const Frame none = render(caps(), scene, s);
    for (const Frame* f : {&none, &one, &many}) {
      ASSERT_TRUE(allFinite(f->light_map));
      EXPECT_TRUE(saneImage(f->image));
    }
    const TexelStats a = stats(one), b = stats(many), z = stats(none);
    EXPECT_EQ(b.count, 64 * 64);
    for (int c = 0; c < 3; ++c) {
      EXPECT_LT(std::abs(b.mean[c] - a.mean[c]) / a.mean[c], 0.01) << "mean drift, ch " << c;
      EXPECT_LT(std::abs(a.mean[c] - z.mean[c]) / z.mean[c], 0.01) << "ch " << c;
      EXPECT_NEAR(b.min[c], z.mean[c], 0.01 * z.mean[c]) << "ch " << c;
      EXPECT_NEAR(b.max[c], z.mean[c], 0.01 * z.mean[c]) << "ch " << c;
    }
  }
}

// Two charts far apart in UV with different constant irradiance (1.0 and 0.5: the second
// chart's normals lean 60 degrees away from the light).
Mesh twoCharts() {
  Mesh m;
  m.name = "two charts";
  auto chart = [&](float x0, glm::vec3 normal, glm::vec2 uv0, float uv_size) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    constexpr float kSide = 0.02f;
    m.positions.insert(m.positions.end(),
                       {{x0, 0, 0}, {x0 + kSide, 0, 0}, {x0 + kSide, kSide, 0}, {x0, kSide, 0}});
    m.normals.insert(m.normals.end(), 4, normal);
    m.tangents.insert(m.tangents.end(), 4, glm::vec4(1, 0, 0, 1));
    m.uv0.insert(m.uv0.end(), {uv0, uv0 + glm::vec2(uv_size, 0), uv0 + glm::vec2(uv_size),
                               uv0 + glm::vec2(0, uv_size)});
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  };
  chart(-0.03f, {0, 0, 1}, {0.05f, 0.05f}, 0.35f);
  chart(0.01f, {std::sin(glm::radians(60.0f)), 0, 0.5f}, {0.6f, 0.6f}, 0.35f);
  return m;
}

TEST_F(ExtremesTest, SixtyFourPassesLeakNoEnergyAcrossChartGaps) {
  Scene scene = quadScene(0.02f, test::light({0, 0, 1}, 1.0f));
  scene.objects[0].mesh = twoCharts();
  scene.camera.position = {0, 0.01f, 0.15f};
  scene.camera.target = {0, 0.01f, 0};
  scene.camera.near_m = 0.05f;
  constexpr int kSize = 64;
  RenderSettings s = smallSettings(kSize, 0);
  const Frame irradiance = render(caps(), scene, s);
  s.blur_passes = 64;
  const Frame blurred = render(caps(), scene, s);
  ASSERT_TRUE(allFinite(blurred.light_map));
  EXPECT_TRUE(saneImage(blurred.image));
  // Which chart covers each texel, from the unblurred map, and the ring dilation reaches.
  auto chart_of = [&](int x, int y) {
    if (!(test::texel(irradiance.light_map, kSize, x, y)[3] > 0.5f)) return -1;
    return x < kSize / 2 ? 0 : 1;
  };
  auto ring_of = [&](int x, int y) {
    for (int dy = -s.dilation_texels; dy <= s.dilation_texels; ++dy) {
      for (int dx = -s.dilation_texels; dx <= s.dilation_texels; ++dx) {
        const int u = x + dx, v = y + dy;
        if (u >= 0 && v >= 0 && u < kSize && v < kSize && chart_of(u, v) >= 0)
          return chart_of(u, v);
      }
    }
    return -1;
  };
  const float expected[2] = {1.0f, 0.5f};
  for (int c = 0; c < 2; ++c) {
    const TexelStats before = stats(irradiance, [&](int x, int y) { return chart_of(x, y) == c; });
    const TexelStats after = stats(blurred, [&](int x, int y) { return chart_of(x, y) == c; });
    ASSERT_GT(before.count, 300) << c;
    EXPECT_NEAR(before.mean.r, expected[c], 0.01 * expected[c]) << "chart " << c;
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_LT(std::abs(after.mean[ch] - before.mean[ch]) / before.mean[ch], 0.01)
          << "chart " << c << " ch " << ch;
      EXPECT_NEAR(after.min[ch], expected[c], 0.01 * expected[c]) << "chart " << c;
      EXPECT_NEAR(after.max[ch], expected[c], 0.01 * expected[c]) << "chart " << c;
    }
  }
  int ring = 0, touched = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      if (chart_of(x, y) >= 0) continue;
      const float* t = test::texel(blurred.light_map, kSize, x, y);
      const int owner = ring_of(x, y);
      if (owner >= 0) {
        ++ring;
        EXPECT_NEAR(t[0], expected[owner], 0.01f * expected[owner]) << x << "," << y;
      } else if (t[0] != 0.0f || t[1] != 0.0f || t[2] != 0.0f || t[3] != 0.0f) {
        ++touched;
      }
    }
  }
  EXPECT_GT(ring, 100);
  EXPECT_EQ(touched, 0) << "gutter texels beyond the dilation ring hold light";
}

// Each of K passes carries 1/K of the profile's variance, so as K grows the result converges
// (32 and 64 passes are closer than 4 and 64) and the mean stays put.
TEST_F(ExtremesTest, SixtyFourPassesOnTheHeadConvergeStayFiniteAndInRange) {
  const Frame none = render(caps(), smallHead(), smallSettings(64, 0));
  const Frame one = render(caps(), smallHead(), smallSettings(64, 1));
  const Frame four = render(caps(), smallHead(), smallSettings(64, 4));
  const Frame half = render(caps(), smallHead(), smallSettings(64, 32));
  const Frame many = render(caps(), smallHead(), smallSettings(64, 64));
  ASSERT_TRUE(allFinite(many.light_map));
  EXPECT_TRUE(saneImage(many.image));
  EXPECT_TRUE(withinRange(many, stats(none), 2e-3f));
  auto mean_difference = [&](const Frame& a, const Frame& b) {
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < a.light_map.size(); i += 4) {
      if (!(none.light_map[i + 3] > 0.5f)) continue;
      for (int c = 0; c < 3; ++c) sum += std::abs(a.light_map[i + c] - b.light_map[i + c]);
      n += 3;
    }
    return sum / n;
  };
  const double d4 = mean_difference(four, many), d32 = mean_difference(half, many);
  const TexelStats m1 =
      stats(one, [&](int x, int y) { return test::texel(none.light_map, 64, x, y)[3] > 0.5f; });
  const TexelStats m64 =
      stats(many, [&](int x, int y) { return test::texel(none.light_map, 64, x, y)[3] > 0.5f; });
  std::printf(
      "[extremes] head: |4 - 64 passes| %.2e, |32 - 64 passes| %.2e; mean red 1 pass "
      "%.4f, 64 passes %.4f\n",
      d4, d32, m1.mean.r, m64.mean.r);
  EXPECT_LT(d32, 0.5 * d4);
  for (int c = 0; c < 3; ++c) EXPECT_LT(std::abs(m64.mean[c] - m1.mean[c]) / m1.mean[c], 0.01);
}

// --- Kernel multipliers and radii -------------------------------------------------------

Scene headWithKernelMultiplier(std::uint8_t value) {
  Scene scene = smallHead();
  Image& k = *scene.objects[0].material.kernel_size_map;
  std::fill(k.pixels.begin(), k.pixels.end(), value);
  return scene;
}

TEST_F(ExtremesTest, KernelMultiplierZeroIsTheIdentityAnd255StaysInRange) {
  const Frame none = render(caps(), smallHead(), smallSettings(64, 0));
  const Frame zero = render(caps(), headWithKernelMultiplier(0), smallSettings(64, 4));
  const Frame full = render(caps(), headWithKernelMultiplier(255), smallSettings(64, 4));
  for (const Frame* f : {&zero, &full}) {
    ASSERT_TRUE(allFinite(f->light_map));
    EXPECT_TRUE(saneImage(f->image));
  }
  int differing = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const float* a = test::texel(none.light_map, 64, x, y);
      const float* b = test::texel(zero.light_map, 64, x, y);
      if (!(a[3] > 0.5f)) continue;  // gutters: dilated by the blur, empty without
      for (int c = 0; c < 3; ++c) differing += std::abs(a[c] - b[c]) > 1e-3f * (1.0f + a[c]);
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_TRUE(withinRange(full, stats(none), 2e-3f));
}

TEST_F(ExtremesTest, PoissonRadiusLargerThanTheLightMapStaysFiniteAndInRange) {
  // blur_radius_scale 100: one pass's disc is ~290 mm of skin, wider than the whole head and
  // so than the light map; taps land outside [0, 1] and clamp to the edge.
  RenderSettings s = smallSettings(64, 1);
  s.blur_radius_scale = 100.0f;
  const Frame none = render(caps(), smallHead(), smallSettings(64, 0));
  const Frame wide = render(caps(), smallHead(), s);
  ASSERT_TRUE(allFinite(wide.light_map));
  EXPECT_TRUE(saneImage(wide.image));
  EXPECT_TRUE(withinRange(wide, stats(none), 2e-3f));
  // How much blur is left: where every tap but the centre leaves the map or lands on a gutter,
  // coverage normalisation returns the centre texel, i.e. no blur at all.
  const Frame fitted = render(caps(), smallHead(), smallSettings(64, 1));
  auto change = [&](const Frame& f) {
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < f.light_map.size(); i += 4) {
      if (!(none.light_map[i + 3] > 0.5f)) continue;
      sum += std::abs(f.light_map[i] - none.light_map[i]);
      ++n;
    }
    return sum / n;
  };
  std::printf("[extremes] blur scale 100: mean change of red by the blur %.4f (scale 1: %.4f)\n",
              change(wide), change(fitted));
  // A constant stays constant however wide the disc: the weights are normalised by coverage.
  const Frame quad = render(caps(), quadScene(0.02f, test::light({0, 0, 1}, 1.0f)), s);
  ASSERT_TRUE(allFinite(quad.light_map));
  const TexelStats q = stats(quad);
  EXPECT_NEAR(q.min.r, 1.0f, 1e-2f);
  EXPECT_NEAR(q.max.r, 1.0f, 1e-2f);
  // Across charts that wide a disc does mix the two charts' light: measured, not bounded.
  Scene two = quadScene(0.02f, test::light({0, 0, 1}, 1.0f));
  two.objects[0].mesh = twoCharts();
  const Frame mixed = render(caps(), two, s);
  ASSERT_TRUE(allFinite(mixed.light_map));
  const TexelStats left = stats(mixed, [&](int x, int y) {
    return x < 32 && test::texel(mixed.light_map, 64, x, y)[3] > 0.5f && x > 4 && y > 4 && x < 24 &&
           y < 24;
  });
  std::printf(
      "[extremes] blur scale 100: chart of irradiance 1.0 next to one of 0.5 now "
      "averages %.3f\n",
      left.mean.r);
  EXPECT_GE(left.min.r, 0.5f - 1e-3f);
  EXPECT_LE(left.max.r, 1.0f + 1e-3f);
}

// --- Light intensities and formats ------------------------------------------------------

const char* formatName(LightMapFormatPreference f) {
  return f == LightMapFormatPreference::kRgba8 ? "RGBA8" : "RGBA16F";
}

TEST_F(ExtremesTest, LightIntensitiesZeroTinyAndHugeInBothFormats) {
  for (auto format : {LightMapFormatPreference::kRgba16f, LightMapFormatPreference::kRgba8}) {
    for (float intensity : {0.0f, 1e-6f, 1e5f}) {
      SCOPED_TRACE(std::string(formatName(format)) + " intensity " + std::to_string(intensity));
      RenderSettings s = smallSettings(32, 2);
      s.light_map_format = format;
      // Head-on quad: irradiance = intensity on every texel.
      const Frame quad = render(caps(), quadScene(0.02f, test::light({0, 0, 1}, intensity)), s);
      // !!! BUG (RGBA16F, intensity 1e5): the irradiance pass stores 1e5 into a half-float
      // target, whose largest value is 65504, and gets +Inf.
      EXPECT_TRUE(allFinite(quad.light_map));
      EXPECT_TRUE(saneImage(quad.image, false));
      const TexelStats q = stats(quad);
      std::printf("[extremes] %s, light %g: light map holds %g..%g\n", formatName(format),
                  intensity, q.min.r, q.max.r);
      const float headroom = format == LightMapFormatPreference::kRgba8 ? 4.0f : 65504.0f;
      const float expected = std::min(intensity, headroom);
      if (intensity < 1e-3f && format == LightMapFormatPreference::kRgba8) {
        EXPECT_EQ(q.max.r, 0.0f) << "RGBA8 holds irradiance in steps of 4/255";
      } else if (intensity < 1e-3f) {
        EXPECT_NEAR(q.mean.r, expected, 0.05f * expected + 1e-12f);  // fp16 subnormal steps
      } else if (std::isfinite(q.max.r)) {
        EXPECT_NEAR(q.mean.r, expected, 0.01f * expected) << "clamped to the format's range";
      }
      EXPECT_GE(q.min.r, 0.0f);
      // The centre of the image shows the quad: black at 0 light, white (tone-mapped, never
      // wrapped) at 1e5.
      const auto centre = pixel(quad.image, kWidth / 2, kHeight / 2);
      if (intensity == 0.0f) {
        EXPECT_EQ(centre[0], 0);
      }
      if (intensity > 1e4f) {
        EXPECT_EQ(centre[0], 255);
        EXPECT_EQ(centre[2], 255);
      }
      // The default head under the same intensity, its two lights scaled.
      Scene head = smallHead();
      for (auto& l : head.lights) l.intensity = intensity;
      const Frame h = render(caps(), head, s);
      EXPECT_TRUE(allFinite(h.light_map));
      EXPECT_TRUE(saneImage(h.image));
    }
  }
}

// A smooth gradient: a strip whose normals turn from facing the light (u = 0) to grazing
// (u = 1), so irradiance falls as cos from `intensity` to 0 across the light map.
Scene gradientScene(float intensity) {
  Mesh m;
  m.name = "gradient strip";
  constexpr int kColumns = 64;
  for (int i = 0; i <= kColumns; ++i) {
    const float u = float(i) / kColumns;
    const float theta = u * glm::radians(90.0f);
    const float x = -0.05f + 0.1f * u;
    for (float v : {0.0f, 1.0f}) {
      m.positions.push_back({x, -0.02f + 0.04f * v, 0.0f});
      m.normals.push_back({std::sin(theta), 0.0f, std::cos(theta)});
      m.tangents.push_back({1, 0, 0, 1});
      m.uv0.push_back({u, v});
    }
    if (i > 0) {
      const auto b = static_cast<std::uint32_t>(2 * (i - 1));
      m.indices.insert(m.indices.end(), {b, b + 2, b + 3, b, b + 3, b + 1});
    }
  }
  Scene scene;
  scene.objects.push_back(test::skinObject(std::move(m)));
  scene.lights = {test::light({0, 0, 1}, intensity)};
  scene.camera.position = {0, 0, 0.2f};
  scene.camera.near_m = 0.05f;
  scene.camera.far_m = 1.0f;
  return scene;
}

TEST_F(ExtremesTest, Rgba8BandingAtLowLightIsMeasured) {
  constexpr int kSize = 256;
  std::printf(
      "[extremes] banding: distinct levels along a cos gradient of %d texels "
      "(light map red) and across the %d-pixel image row\n",
      kSize, kWidth);
  for (float intensity : {1.0f, 0.1f, 0.01f, 1e-3f, 1e-4f}) {
    int levels[2] = {}, image_levels[2] = {};
    int i = 0;
    for (auto format : {LightMapFormatPreference::kRgba8, LightMapFormatPreference::kRgba16f}) {
      RenderSettings s = smallSettings(kSize, 0);
      s.light_map_format = format;
      const Frame f = render(caps(), gradientScene(intensity), s);
      ASSERT_TRUE(allFinite(f.light_map));
      EXPECT_TRUE(saneImage(f.image, false));
      std::set<float> row;
      for (int x = 0; x < kSize; ++x) row.insert(test::texel(f.light_map, kSize, x, kSize / 2)[0]);
      std::set<int> image_row;
      for (int x = 0; x < kWidth; ++x) image_row.insert(pixel(f.image, x, kHeight / 2)[0]);
      levels[i] = static_cast<int>(row.size());
      image_levels[i++] = static_cast<int>(image_row.size());
    }
    std::printf(
        "[extremes]   intensity %-6g RGBA8 %3d levels (image %2d), RGBA16F %3d levels "
        "(image %2d)\n",
        intensity, levels[0], image_levels[0], levels[1], image_levels[1]);
    // RGBA8 holds irradiance / 4 in 1/255 steps: at most intensity * 255 / 4 + 1 levels.
    EXPECT_LE(levels[0], static_cast<int>(intensity * 255.0f / 4.0f) + 2);
    EXPECT_GT(levels[1], kSize / 2) << "RGBA16F keeps the gradient smooth";
  }
}

// --- Light directions -----------------------------------------------------------------

TEST_F(ExtremesTest, GrazingLightGivesZeroOrTinyIrradianceNeverNaN) {
  for (float cos_angle : {0.0f, 1e-7f, -1e-7f}) {
    for (bool shadow : {false, true}) {
      for (float intensity : {1.0f, 1e5f}) {
        SCOPED_TRACE("N.L " + std::to_string(cos_angle) + (shadow ? " shadowed" : ""));
        const DirectionalLight l = test::light({1.0f, 0.0f, cos_angle}, intensity, shadow);
        const Frame f = render(caps(), quadScene(0.02f, l), smallSettings(32, 2));
        ASSERT_TRUE(allFinite(f.light_map));
        EXPECT_TRUE(saneImage(f.image, false));
        const TexelStats s = stats(f);
        EXPECT_GE(s.min.r, 0.0f);
        EXPECT_LE(s.max.r, intensity * std::max(cos_angle, 0.0f) * 1.01f + 1e-7f);
      }
    }
  }
}

TEST_F(ExtremesTest, LightExactlyBehindTheHeadLightsOnlyTheBack) {
  for (bool shadow : {false, true}) {
    Scene scene = smallHead();
    scene.lights = {test::light({0, 0, -1}, 1.0f, shadow)};
    scene.ambient = {};  // the directional light alone: the ambient would light the face too
    const Frame f = render(caps(), scene, smallSettings(64, 2));
    ASSERT_TRUE(allFinite(f.light_map));
    EXPECT_TRUE(saneImage(f.image));
    // The face: within 60 degrees of +Z (whose normals all face forward); the back: within 60
    // degrees of -Z. Elevations within 30 degrees of level, covered texels only.
    auto region = [&f](bool back_of_head) {
      return [&f, back_of_head](int x, int y) {
        const test::HeadTexel t = test::headTexel(x, y, f.size);
        const float from_axis =
            back_of_head ? 180.0f - std::abs(t.azimuth_deg) : std::abs(t.azimuth_deg);
        return t.on_skin && from_axis < 60.0f && std::abs(t.elevation_deg) < 30.0f &&
               test::texel(f.light_map, f.size, x, y)[3] > 0.5f;
      };
    };
    const TexelStats face = stats(f, region(false)), back = stats(f, region(true));
    EXPECT_GT(back.mean.r, 0.5);
    EXPECT_LT(face.mean.r, 0.02 * back.mean.r);
    // The camera looks at the face: no light reaches it, no specular either: near black.
    const auto centre = pixel(f.image, kWidth / 2, kHeight / 2);
    EXPECT_LT(centre[0], 10);
  }
}

TEST_F(ExtremesTest, LightsWithNoDirectionOrAlongTheUpAxisAreHarmless) {
  // A directional light has no position, so "a light inside the head" has no literal
  // meaning; the degenerate cases a scene file or an animation can produce are a zero or NaN
  // direction (a light at the shaded point itself), which must light nothing, and a light
  // exactly along +-Y, where the shadow frustum's up vector changes.
  const Frame reference = render(caps(), smallHead(), smallSettings(64, 2));
  for (glm::vec3 d : {glm::vec3(0.0f), glm::vec3(kNan)}) {
    Scene scene = smallHead();
    DirectionalLight l;
    l.direction = d;  // not normalised: test::light would
    l.intensity = 1.0f;
    l.casts_shadow = true;
    scene.lights.insert(scene.lights.begin(), l);  // first, so it owns the shadow map
    const Frame f = render(caps(), scene, smallSettings(64, 2));
    ASSERT_TRUE(allFinite(f.light_map)) << d.x;
    EXPECT_TRUE(saneImage(f.image)) << d.x;
    // The head's own key light loses the shadow map to the degenerate light; nothing else
    // changes, so the result lies between the unshadowed and shadowed reference.
    Scene open = smallHead();
    for (auto& light : open.lights) light.casts_shadow = false;
    const Frame unshadowed = render(caps(), open, smallSettings(64, 2));
    double diff = 0;
    for (std::size_t i = 0; i < f.light_map.size(); ++i)
      diff = std::max(diff, double(std::abs(f.light_map[i] - unshadowed.light_map[i])));
    EXPECT_LT(diff, 1e-3) << "a direction-less light adds no light";
  }
  for (float y : {1.0f, -1.0f}) {
    Scene scene = smallHead();
    scene.lights = {test::light({0, y, 0}, 1.0f, true)};
    const Frame f = render(caps(), scene, smallSettings(64, 2));
    ASSERT_TRUE(allFinite(f.light_map)) << y;
    EXPECT_TRUE(saneImage(f.image)) << y;
    EXPECT_GT(stats(f).max.r, 0.5f) << "the crown or the chin is lit";
  }
  EXPECT_TRUE(allFinite(reference.light_map));
}

// --- Degenerate meshes ------------------------------------------------------------------

TEST_F(ExtremesTest, ZeroAndNanNormalsLightNothingAndPoisonNothing) {
  struct Case {
    const char* name;
    std::function<void(Mesh&)> edit;
  };
  const Case cases[] = {
      {"all normals zero", [](Mesh& m) { m.normals.assign(4, glm::vec3(0.0f)); }},
      {"one normal zero", [](Mesh& m) { m.normals[0] = glm::vec3(0.0f); }},
      {"one normal NaN", [](Mesh& m) { m.normals[1] = glm::vec3(kNan); }},
      {"all normals NaN", [](Mesh& m) { m.normals.assign(4, glm::vec3(kNan)); }},
  };
  for (const Case& c : cases) {
    for (bool cull : {false, true}) {
      SCOPED_TRACE(std::string(c.name) + (cull ? ", culled" : ""));
      Scene scene = quadScene(0.02f, test::light({0.3f, 0.2f, 1.0f}, 1.0f, true));
      c.edit(scene.objects[0].mesh.edit());
      RenderSettings s = smallSettings(32, 2);
      s.cull = cull;
      const Frame f = render(caps(), scene, s);
      ASSERT_TRUE(allFinite(f.light_map));
      EXPECT_TRUE(saneImage(f.image, false));
      const TexelStats st = stats(f);
      EXPECT_GE(st.min.r, 0.0f);
      EXPECT_LE(st.max.r, 1.0f + 1e-3f);
    }
  }
}

TEST_F(ExtremesTest, ZeroAreaTrianglesInUvAndIn3dAreHarmless) {
  Scene plain = quadScene(0.02f, test::light({0, 0, 1}, 1.0f));
  plain.objects[0].mesh = test::makeQuad(0.02f, 0.0f, 0.0f, 0.5f);  // UVs 0..0.5
  const Frame reference = render(caps(), plain, smallSettings(32, 2));

  // Zero UV area: distinct positions, one UV point, and a UV line: rasterise to nothing.
  Scene uv = plain;
  Mesh& m = uv.objects[0].mesh.edit();
  auto add = [](Mesh& mesh, std::initializer_list<glm::vec3> p, std::initializer_list<glm::vec2> t,
                glm::vec3 normal) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), p);
    mesh.uv0.insert(mesh.uv0.end(), t);
    mesh.normals.insert(mesh.normals.end(), p.size(), normal);
    mesh.tangents.insert(mesh.tangents.end(), p.size(), glm::vec4(1, 0, 0, 1));
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2});
  };
  add(m, {{0, 0, 0.01f}, {0.01f, 0, 0.01f}, {0, 0.01f, 0.01f}},
      {{0.7f, 0.7f}, {0.7f, 0.7f}, {0.7f, 0.7f}}, {0, 0, 1});
  add(m, {{0, 0, 0.01f}, {0.01f, 0, 0.01f}, {0, 0.01f, 0.01f}},
      {{0.6f, 0.6f}, {0.8f, 0.8f}, {0.9f, 0.9f}}, {0, 0, 1});
  const Frame f_uv = render(caps(), uv, smallSettings(32, 2));
  ASSERT_TRUE(allFinite(f_uv.light_map));
  EXPECT_TRUE(saneImage(f_uv.image, false));
  EXPECT_EQ(f_uv.light_map, reference.light_map) << "zero-UV-area triangles cover no texel";

  // Zero 3-D area with UV area: one point, and a line. The stretch map holds its minimum
  // (2^-10 mm per texel) there, so the disc spans thousands of texels; still a convex mix.
  Scene flat = plain;
  Mesh& n = flat.objects[0].mesh.edit();
  add(n, {{0.005f, 0.005f, 0}, {0.005f, 0.005f, 0}, {0.005f, 0.005f, 0}},
      {{0.6f, 0.1f}, {0.95f, 0.1f}, {0.95f, 0.45f}}, {0, 0, 1});
  add(n, {{0, 0, 0}, {0.01f, 0, 0}, {0.005f, 0, 0}}, {{0.6f, 0.6f}, {0.95f, 0.6f}, {0.95f, 0.95f}},
      {0.6f, 0, 0.8f});
  const Frame f_3d = render(caps(), flat, smallSettings(32, 2));
  ASSERT_TRUE(allFinite(f_3d.light_map));
  EXPECT_TRUE(saneImage(f_3d.image, false));
  const TexelStats st = stats(f_3d);
  EXPECT_GE(st.min.r, 0.8f - 1e-3f);
  EXPECT_LE(st.max.r, 1.0f + 1e-3f);
}

TEST_F(ExtremesTest, UvsExactlyOnZeroAndOneCoverEveryTexel) {
  for (int size : {16, 64}) {
    const Frame f =
        render(caps(), quadScene(0.05f, test::light({0, 0, 1}, 1.0f)), smallSettings(size, 2));
    ASSERT_TRUE(allFinite(f.light_map));
    EXPECT_TRUE(saneImage(f.image, false));
    const TexelStats s = stats(f);
    EXPECT_EQ(s.count, size * size) << "every texel, the first and last row and column included";
    EXPECT_NEAR(s.min.r, 1.0f, 1e-3f);
    EXPECT_NEAR(s.max.r, 1.0f, 1e-3f);
  }
}

// --- Cameras ------------------------------------------------------------------------------

TEST_F(ExtremesTest, CameraFromOneMillimetreToTenKilometres) {
  for (bool cull : {false, true}) {
    RenderSettings s = smallSettings(64, 2);
    s.cull = cull;
    Renderer r(caps(), smallHead(), s);
    r.renderFrame();
    const auto reference = r.lightMapLinear();
    for (double d : {0.001, 0.01, 0.05, 0.3, 1.0, 10.0, 100.0, 1e3, 1e4}) {
      SCOPED_TRACE("distance " + std::to_string(d) + (cull ? " culled" : ""));
      OrbitCamera orbit;
      orbit.distance_m = d;
      r.setCamera(orbitCameraAround(r.headCenter(), r.headRadius(), orbit));
      r.renderFrame();
      const auto lm = r.lightMapLinear();
      ASSERT_TRUE(allFinite(lm));
      if (!cull) {
        EXPECT_EQ(lm, reference) << "the light map does not depend on the camera";
      }
      const auto image = r.finalImageRgba8();
      const bool inside = d <= 0.05;  // the head's surface lies 0.06..0.12 m from its centre
      EXPECT_TRUE(saneImage(image));
      const int head = backgroundDiffering(image);
      if (inside) {
        EXPECT_EQ(head, 0) << "inside the head every face is a back face: background";
      } else if (d <= 1.0) {
        EXPECT_GT(head, kWidth * kHeight / 50);
      } else if (d >= 1e3) {
        EXPECT_LE(head, 2) << "a head 1 km away is under a pixel";
      }
    }
  }
}

TEST_F(ExtremesTest, NearFarRatiosUpToAMillionKeepTheImage) {
  Renderer r(caps(), smallHead(), smallSettings(64, 2));
  r.renderFrame();
  const auto reference = r.finalImageRgba8();
  for (auto [near, far] :
       {std::pair{1e-5f, 10.0f}, std::pair{1e-3f, 1e3f}, std::pair{1e-4f, 100.0f}}) {
    Camera c = r.camera();
    c.near_m = near;
    c.far_m = far;
    r.setCamera(c);
    r.renderFrame();
    const auto image = r.finalImageRgba8();
    EXPECT_TRUE(saneImage(image));
    double sum = 0;
    int big = 0;
    for (std::size_t i = 0; i < image.size(); ++i) {
      const int d = std::abs(image[i] - reference[i]);
      sum += d;
      big += d > 8;
    }
    EXPECT_LT(sum / image.size(), 0.5) << near << ".." << far;
    EXPECT_LT(big, 12) << near << ".." << far << ": depth fighting";
  }
}

TEST_F(ExtremesTest, CameraAtTheHeadCentreLookingOutSeesBackground) {
  for (bool cull : {false, true}) {
    RenderSettings s = smallSettings(64, 2);
    s.cull = cull;
    Renderer r(caps(), smallHead(), s);
    Camera c = r.camera();
    c.position = glm::vec3(r.headCenter());
    c.target = c.position + glm::vec3(0, 0, 1);
    c.near_m = 1e-4f;
    c.far_m = 1.0f;
    r.setCamera(c);
    r.renderFrame();
    ASSERT_TRUE(allFinite(r.lightMapLinear()));
    EXPECT_TRUE(saneImage(r.finalImageRgba8()));
    EXPECT_EQ(backgroundDiffering(r.finalImageRgba8()), 0);
  }
}

TEST_F(ExtremesTest, DegenerateCameraFramesAreBackgroundNotGarbage) {
  // A camera on its own target, and one whose up vector is its view direction: no view
  // matrix exists (glm::lookAt gives NaN). Nothing may be drawn from NaN clip coordinates.
  for (bool cull : {false, true}) {
    RenderSettings s = smallSettings(64, 2);
    s.cull = cull;
    Renderer r(caps(), smallHead(), s);
    Camera on_target = r.camera();
    on_target.target = on_target.position;
    Camera up_along_view = r.camera();
    up_along_view.up = glm::normalize(up_along_view.target - up_along_view.position);
    for (const Camera& c : {on_target, up_along_view}) {
      r.setCamera(c);
      r.renderFrame();
      ASSERT_TRUE(allFinite(r.lightMapLinear()));
      EXPECT_TRUE(saneImage(r.finalImageRgba8()));
    }
  }
}

// --- Shadow-map bias ----------------------------------------------------------------------

Mesh box(glm::vec3 lo, glm::vec3 hi) {
  Mesh m;
  m.name = "box";
  const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z},
                          {lo.x, hi.y, lo.z}, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z},
                          {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  // Each face CCW seen from outside.
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  const glm::vec3 normals[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0},
                                {0, 1, 0},  {1, 0, 0}, {-1, 0, 0}};
  for (int f = 0; f < 6; ++f) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    for (int k = 0; k < 4; ++k) {
      m.positions.push_back(c[faces[f][k]]);
      m.normals.push_back(normals[f]);
      m.tangents.push_back({1, 0, 0, 1});
      m.uv0.push_back({k == 1 || k == 2 ? 1.0f : 0.0f, k >= 2 ? 1.0f : 0.0f});
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

// A 0.4 m plane (skin, so it has a light map) with a 0.1 m cube standing on it (opaque, a
// caster), the light tilted by `theta` from the plane's normal towards +x: the box's shadow
// covers x in [-0.05 - 0.1 tan(theta), 0.05] for |y| < 0.05.
TEST_F(ExtremesTest, ShadowBiasNeitherAcnesNorPeterPans) {
  constexpr int kSize = 512;
  constexpr float kPlane = 0.4f;
  for (int shadow_size : {256, 2048}) {
    for (float theta_deg : {30.0f, 60.0f, 75.0f, 85.0f}) {
      SCOPED_TRACE("shadow map " + std::to_string(shadow_size) + ", light at " +
                   std::to_string(theta_deg) + " deg");
      const float theta = glm::radians(theta_deg);
      Scene scene =
          quadScene(kPlane, test::light({std::sin(theta), 0, std::cos(theta)}, 1.0f, true));
      SceneObject cube;
      cube.mesh = box({-0.05f, -0.05f, 0.0f}, {0.05f, 0.05f, 0.1f});
      cube.role = MeshRole::kOpaque;
      scene.objects.push_back(cube);
      scene.camera.position = {0, -0.6f, 1.2f};
      RenderSettings s = smallSettings(kSize, 0);
      s.shadow_map_size = shadow_size;
      Renderer r(caps(), scene, s);
      r.renderFrame();
      const Frame f{r.lightMapLinear(), r.finalImageRgba8(), kSize};
      ASSERT_TRUE(allFinite(f.light_map));
      EXPECT_TRUE(saneImage(f.image, false));
      const float lit = std::cos(theta);
      const double shadow_texel_m = 2.0 * r.headRadius() * 1.05 / shadow_size;
      const double texel_m = kPlane / kSize;
      // Along the light's direction projected on the plane one shadow texel spans
      // texel / cos(theta) of plane.
      const double tolerance = 2.0 * shadow_texel_m / std::cos(theta) + texel_m;
      auto x_of = [&](int i) { return -kPlane / 2 + (i + 0.5) * texel_m; };
      const double shadow_lo = -0.05 - 0.1 * std::tan(theta), shadow_hi = 0.05;
      // Acne: every texel clearly outside the shadow is fully lit.
      int acne = 0;
      for (int j = 0; j < kSize; ++j) {
        for (int i = 0; i < kSize; ++i) {
          const double x = x_of(i), y = x_of(j);
          const bool near_shadow = std::abs(y) < 0.05 + tolerance && x > shadow_lo - tolerance &&
                                   x < shadow_hi + tolerance;
          if (near_shadow) continue;
          acne += test::texel(f.light_map, kSize, i, j)[0] < 0.99f * lit;
        }
      }
      EXPECT_EQ(acne, 0) << "lit texels darkened by self-shadowing";
      // Peter-panning: along y = 0, the shadow's edges against the analytic ones.
      const int row = kSize / 2;
      int first = -1, last = -1;
      for (int i = 0; i < kSize; ++i) {
        if (test::texel(f.light_map, kSize, i, row)[0] < 0.5f * lit) {
          if (first < 0) first = i;
          last = i;
        }
      }
      ASSERT_GE(last, 0) << "no shadow at all";
      const double hi_error = (x_of(last) + texel_m / 2) - shadow_hi;
      std::printf(
          "[extremes] shadow %4d, light %2.0f deg: contact edge off by %+.2f shadow "
          "texels%s\n",
          shadow_size, theta_deg, hi_error / (shadow_texel_m / std::cos(theta)),
          hi_error < 0 ? " (light leaks under the box)" : "");
      EXPECT_LT(std::abs(hi_error), tolerance) << "the shadow detaches from the contact edge";
      if (shadow_lo > -kPlane / 2 + tolerance) {
        const double lo_error = (x_of(first) - texel_m / 2) - shadow_lo;
        EXPECT_LT(std::abs(lo_error), tolerance) << "far end of the shadow";
      }
    }
  }
}

// --- Far from the origin ------------------------------------------------------------------

TEST_F(ExtremesTest, HeadOneKilometreFromTheOriginGivesTheSameLightMap) {
  const Scene at_origin = smallHead();
  for (glm::vec3 offset :
       {glm::vec3(1000, 0, 0), glm::vec3(-700, 500, 700), glm::vec3(0, 0, 1e5f)}) {
    SCOPED_TRACE("offset " + std::to_string(glm::length(offset)) + " m");
    Scene far = at_origin;
    for (auto& o : far.objects) o.model = glm::translate(glm::mat4(1.0f), offset) * o.model;
    far.camera.position += offset;
    far.camera.target += offset;
    // The scene's camera is float: 100 km out its position is only good to ~4 mm (half an ulp
    // of 1e5), which moves the cull mask's edge. The reference sees the camera exactly where
    // the far one ended up, relative to the head, so what is compared is the renderer's own
    // precision, not the input's rounding.
    Scene near = at_origin;
    near.camera.position = glm::vec3(glm::dvec3(far.camera.position) - glm::dvec3(offset));
    near.camera.target = glm::vec3(glm::dvec3(far.camera.target) - glm::dvec3(offset));
    const Frame reference = render(caps(), near, smallSettings(64, 2));
    const Frame f = render(caps(), far, smallSettings(64, 2));
    ASSERT_TRUE(allFinite(f.light_map));
    EXPECT_TRUE(saneImage(f.image));
    double worst = 0, sum = 0;
    int off = 0;
    for (std::size_t i = 0; i < f.light_map.size(); ++i) {
      const double d = std::abs(f.light_map[i] - reference.light_map[i]);
      worst = std::max(worst, d);
      sum += d;
      off += d > 0.01;
    }
    double image_sum = 0;
    for (std::size_t i = 0; i < f.image.size(); ++i)
      image_sum += std::abs(f.image[i] - reference.image[i]);
    std::printf(
        "[extremes] head %.0f m from the origin: light map max diff %.2e, mean %.2e, "
        "%d values > 0.01; image mean diff %.3f\n",
        glm::length(offset), worst, sum / f.light_map.size(), off, image_sum / f.image.size());
    EXPECT_LT(sum / f.light_map.size(), 1e-3);
    EXPECT_LT(off, static_cast<int>(f.light_map.size() / 500));
    EXPECT_LT(image_sum / f.image.size(), 0.5);
  }
}

// --- The fp16 model against the shader --------------------------------------------------

// The CPU model of poisson_blur.frag in fp32 (test_fp16_model.cpp rounds it to fp16) must be
// the shader's arithmetic: compare it with the real pass on a smooth, fully covered map.
TEST_F(ExtremesTest, Fp16ModelInHighpMatchesTheBlurShader) {
  constexpr int kSize = 32;
  constexpr std::uint8_t kStretch = 128, kKernel = 128;
  PoissonBlurPass pass(true);
  RenderTarget source(kSize, kSize, formats::kRgba16f, DepthAttachment::kNone, "model source");
  RenderTarget target(kSize, kSize, formats::kRgba16f, DepthAttachment::kNone, "model target");
  std::vector<std::uint8_t> stretch(kSize * kSize * 4);
  for (std::size_t i = 0; i < stretch.size(); i += 4) {
    stretch[i] = stretch[i + 1] = kStretch;
    stretch[i + 2] = 0;
    stretch[i + 3] = 255;
  }
  const Texture2D stretch_map(kSize, kSize, formats::kRgba8, stretch.data(),
                              {GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE}, "model stretch");
  const std::vector<std::uint8_t> kernel_bytes(kSize * kSize, kKernel);
  const Texture2D kernel_map(kSize, kSize, formats::kR8, kernel_bytes.data(),
                             {GL_LINEAR, GL_LINEAR, GL_CLAMP_TO_EDGE}, "model kernel");
  std::vector<float> map(kSize * kSize * 4);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      float* t = &map[(y * kSize + x) * 4];
      t[0] = 1.0f + std::sin(x * 0.5f) * std::cos(y * 0.3f);
      t[1] = 0.5f + 0.4f * std::sin(x * 0.2f + y * 0.7f);
      t[2] = 0.25f + 0.2f * std::cos(x * 0.9f);
      t[3] = 1.0f;
    }
  }
  source.uploadRgbaFloat(map);
  const std::vector<float> stored = source.readRgbaFloat();
  BlurPassKernel kernel = fitBlurKernels(1, 12)[0];
  kernel.radius_mm = 5.0f * decodeMmPerTexel(kStretch / 255.0f);  // a 5-texel disc
  BlurInputs inputs;
  inputs.stretch_map = &stretch_map;
  inputs.kernel_size_map = &kernel_map;
  pass.run(source, target, kernel, inputs, 0);
  const std::vector<float> gpu = target.readRgbaFloat();
  test::BlurModelInputs in;
  in.light_map = &stored;
  in.size = kSize;
  in.stretch_encoded = kStretch / 255.0f;
  in.kernel_encoded = kKernel / 255.0f;
  float worst = 0.0f;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 model =
          test::modelBlurTexel(test::Arithmetic{test::Precision::kHighp}, in, kernel, x, y).out;
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(model[c] - gpu[(y * kSize + x) * 4 + c]));
    }
  }
  // fp16 storage of the result (half an ulp of 2 is 1e-3) and 8-bit bilinear weights.
  EXPECT_LT(worst, 6e-3f);
}

}  // namespace
}  // namespace skin
