// The multisampled final pass: a hard edge resolves to the share of the pixel the surface
// covers, in steps of one sample; interiors are what single-sampling gives; the sample count
// used is reported and lowered (with a warning) to what the context takes; what a display is
// blitted is what is read back. And chart_fill: the share of the light map the charts and
// their dilation ring cover.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "base/image_io.hpp"
#include "gl/objects.hpp"
#include "gl_test_env.hpp"
#include "render/renderer.hpp"
#include "setup/settings_resolver.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kWidth = 96;
constexpr int kHeight = 64;

// A flat-lit triangle facing the camera with edges at three different angles: Lambert with
// the light along the normal and no specular, so it has one colour wherever it is shaded.
const glm::vec3 kTriangle[3] = {
    {-0.15f, -0.09f, 0.0f}, {0.16f, -0.04f, 0.0f}, {-0.03f, 0.11f, 0.0f}};

Scene flatTriangleScene() {
  Mesh mesh;
  mesh.name = "triangle";
  mesh.positions.assign(kTriangle, kTriangle + 3);
  mesh.normals.assign(3, {0.0f, 0.0f, 1.0f});
  mesh.tangents.assign(3, {1.0f, 0.0f, 0.0f, 1.0f});
  for (const glm::vec3& p : kTriangle) mesh.uv0.push_back(glm::vec2(p) + 0.5f);
  mesh.indices = {0, 1, 2};
  SceneObject object = test::skinObject(std::move(mesh));
  object.material.base_color_factor = glm::vec4(0.9f, 0.6f, 0.45f, 1.0f);
  object.material.specular_intensity = 0.0f;
  Scene scene;
  scene.objects.push_back(std::move(object));
  scene.lights = {test::light({0.0f, 0.0f, 1.0f}, 0.7f)};
  scene.camera.position = {0.0f, 0.0f, 0.6f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera_from_file = true;
  return scene;
}

RenderSettings flatSettings(int msaa_samples) {
  RenderSettings s;
  s.technique = Technique::kPlain;  // direct Lambert: no light map between the edge and the image
  s.width = kWidth;
  s.height = kHeight;
  s.shadow_map_size = 256;
  s.msaa_samples = msaa_samples;
  return s;
}

// The triangle's corners in window coordinates (GL: y up from the bottom row), projected with
// the camera the renderer builds (its perspective and look-at, in double precision).
std::vector<glm::dvec2> windowTriangle(const Camera& camera) {
  const glm::dmat4 view =
      glm::lookAt(glm::dvec3(camera.position), glm::dvec3(camera.target), glm::dvec3(camera.up));
  const glm::dmat4 projection =
      glm::perspective(glm::radians(static_cast<double>(camera.vertical_fov_deg)),
                       static_cast<double>(kWidth) / kHeight, static_cast<double>(camera.near_m),
                       static_cast<double>(camera.far_m));
  std::vector<glm::dvec2> corners;
  for (const glm::vec3& p : kTriangle) {
    const glm::dvec4 clip = projection * view * glm::dvec4(glm::dvec3(p), 1.0);
    const glm::dvec2 ndc = glm::dvec2(clip) / clip.w;
    corners.push_back({(ndc.x + 1.0) * 0.5 * kWidth, (ndc.y + 1.0) * 0.5 * kHeight});
  }
  return corners;
}

// The area of convex polygon `poly` inside the unit pixel [x, x+1] x [y, y+1]
// (Sutherland-Hodgman against the four sides, then the shoelace formula).
double coverage(std::vector<glm::dvec2> poly, int x, int y) {
  auto clip = [&](auto inside, auto cross) {
    std::vector<glm::dvec2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      if (inside(a)) out.push_back(a);
      if (inside(a) != inside(b)) out.push_back(cross(a, b));
    }
    poly = out;
  };
  const double x0 = x, x1 = x + 1.0, y0 = y, y1 = y + 1.0;
  auto at_x = [](double c) {
    return [c](glm::dvec2 a, glm::dvec2 b) {
      return glm::dvec2(c, a.y + (b.y - a.y) * (c - a.x) / (b.x - a.x));
    };
  };
  auto at_y = [](double c) {
    return [c](glm::dvec2 a, glm::dvec2 b) {
      return glm::dvec2(a.x + (b.x - a.x) * (c - a.y) / (b.y - a.y), c);
    };
  };
  clip([&](glm::dvec2 p) { return p.x >= x0; }, at_x(x0));
  clip([&](glm::dvec2 p) { return p.x <= x1; }, at_x(x1));
  clip([&](glm::dvec2 p) { return p.y >= y0; }, at_y(y0));
  clip([&](glm::dvec2 p) { return p.y <= y1; }, at_y(y1));
  double twice = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return std::abs(twice) * 0.5;
}

struct FlatRender {
  std::vector<std::uint8_t> image;  // top row first
  int samples = 0;
  std::vector<std::string> warnings;
};

FlatRender renderFlat(const GlCapabilities& caps, int msaa_samples) {
  Renderer renderer(caps, flatTriangleScene(), flatSettings(msaa_samples));
  renderer.renderFrame();
  return {renderer.finalImageRgba8(), renderer.msaaSamples(), renderer.warnings()};
}

// Channel c of window pixel (x, y) (GL rows, bottom first) of a top-down image.
int channel(const std::vector<std::uint8_t>& image, int x, int y, int c) {
  return image[(static_cast<std::size_t>(kHeight - 1 - y) * kWidth + x) * 4 + c];
}

bool supports(const GlCapabilities& caps, int samples) {
  const auto& counts = caps.rgba8_sample_counts;
  return std::find(counts.begin(), counts.end(), samples) != counts.end();
}

class MsaaTest : public test::GlTest {};

TEST_F(MsaaTest, ContextReportsItsSampleCounts) {
  // GLES 3.0 and desktop GL 3.0 both require GL_MAX_SAMPLES >= 4.
  EXPECT_GE(caps().max_samples, 4) << caps().renderer;
  ASSERT_FALSE(caps().rgba8_sample_counts.empty());
  for (int s : caps().rgba8_sample_counts) {
    EXPECT_GE(s, 2);
    EXPECT_LE(s, caps().max_samples);
  }
  EXPECT_TRUE(std::is_sorted(caps().rgba8_sample_counts.begin(), caps().rgba8_sample_counts.end()));
}

TEST_F(MsaaTest, EdgePixelsResolveToTheirCoverageInQuarterSteps) {
  if (!supports(caps(), 4)) GTEST_SKIP() << caps().renderer << " has no 4x RGBA8 renderbuffers";
  const FlatRender single = renderFlat(caps(), 1);
  const FlatRender multi = renderFlat(caps(), 4);
  ASSERT_EQ(single.samples, 1);
  ASSERT_EQ(multi.samples, 4);
  EXPECT_TRUE(multi.warnings.empty());
  const std::vector<glm::dvec2> triangle = windowTriangle(flatTriangleScene().camera);

  // The two colours: a pixel the triangle misses and one it covers, from the 1-sample image.
  int background[3], surface[3];
  bool found_background = false, found_surface = false;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double a = coverage(triangle, x, y);
      for (int c = 0; c < 3; ++c) {
        if (a == 0.0 && !found_background) background[c] = channel(single.image, x, y, c);
        if (a == 1.0 && !found_surface) surface[c] = channel(single.image, x, y, c);
      }
      found_background = found_background || a == 0.0;
      found_surface = found_surface || a == 1.0;
    }
  }
  ASSERT_TRUE(found_background && found_surface);
  for (int c = 0; c < 3; ++c) ASSERT_GT(surface[c] - background[c], 60) << c;

  int edge_pixels = 0, interior_pixels = 0, half_covered = 0;
  double single_error = 0.0, multi_error = 0.0, multi_bias = 0.0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double area = coverage(triangle, x, y);
      const bool inside = area == 1.0, outside = area == 0.0;
      // One sample: every pixel is one of the two colours, exactly.
      const bool single_is_surface = channel(single.image, x, y, 0) == surface[0];
      for (int c = 0; c < 3; ++c) {
        const int v = channel(single.image, x, y, c);
        ASSERT_TRUE(v == surface[c] || v == background[c]) << x << "," << y << " c" << c;
      }
      if (inside || outside) {
        // Away from the edge 4 samples change nothing: one shading per pixel either way.
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(channel(multi.image, x, y, c), channel(single.image, x, y, c), 1)
              << x << "," << y << " c" << c;
        }
        interior_pixels += inside;
        continue;
      }
      ++edge_pixels;
      // Four samples: the resolve averages k covered and 4 - k uncovered samples, so every
      // channel is background + k/4 (surface - background) with one k for all channels,
      // rounded to 8 bits (the average of 8-bit values, +-1 for the rounding of each).
      const double red_share =
          double(channel(multi.image, x, y, 0) - background[0]) / (surface[0] - background[0]);
      const int k = static_cast<int>(std::lround(red_share * 4.0));
      ASSERT_GE(k, 0);
      ASSERT_LE(k, 4);
      for (int c = 0; c < 3; ++c) {
        const double expected = background[c] + k / 4.0 * (surface[c] - background[c]);
        EXPECT_NEAR(channel(multi.image, x, y, c), expected, 1.0) << x << "," << y << " c" << c;
      }
      // Four samples tell a share of the pixel to a quarter, not exactly: over every straight
      // edge through a pixel, the standard 4x rotated grid (D3D's and Vulkan's, llvmpipe's)
      // misses the area by at most 0.308, where the edge runs 1:2 and two samples line up
      // (searched over all angles and offsets). A pixel holding a corner is a wedge, not a
      // half-plane: there only one sample's worth of error above that, 0.5, is certain.
      const bool corner = std::any_of(triangle.begin(), triangle.end(), [&](glm::dvec2 p) {
        return static_cast<int>(std::floor(p.x)) == x && static_cast<int>(std::floor(p.y)) == y;
      });
      EXPECT_LE(std::abs(k / 4.0 - area), corner ? 0.5 : 5.0 / 16.0)
          << x << "," << y << " area " << area << " k " << k;
      // Hence a pixel more than 5/16 and less than 11/16 covered is neither colour.
      if (!corner && area > 5.0 / 16.0 && area < 11.0 / 16.0) {
        ++half_covered;
        EXPECT_TRUE(k > 0 && k < 4) << x << "," << y << " area " << area << " k " << k;
      }
      multi_error += std::abs(k / 4.0 - area);
      multi_bias += k / 4.0 - area;
      single_error += std::abs((single_is_surface ? 1.0 : 0.0) - area);
    }
  }
  ASSERT_GT(edge_pixels, 60);
  ASSERT_GT(interior_pixels, 200);
  ASSERT_GT(half_covered, 20);
  // Along the edges the four samples track the covered area. For a vertical edge at a random
  // offset t the one centre sample is off by |step(t > 1/2) - t|, 1/4 on average; samples at
  // x = 1/8, 3/8, 5/8, 7/8 are off by at most 1/8, 1/16 on average. Allow 0.1 for the other
  // angles, and ask at most half the single sample's error on the same edges.
  const double multi_mean = multi_error / edge_pixels, single_mean = single_error / edge_pixels;
  EXPECT_LT(multi_mean, 0.1) << "single-sample mean error " << single_mean;
  EXPECT_LT(multi_mean, 0.5 * single_mean) << multi_mean;
  // No bias: the errors scatter around the exact area (spread ~0.08 a pixel, so the mean of
  // ~200 pixels lies within ~0.006 of zero; 0.03 is five times that).
  EXPECT_LT(std::abs(multi_bias) / edge_pixels, 0.03);
}

TEST_F(MsaaTest, StatsReportTheSamplesUsedAndMemoryCountsThem) {
  if (!supports(caps(), 4)) GTEST_SKIP() << caps().renderer << " has no 4x RGBA8 renderbuffers";
  const int before = liveGlObjects(GlObjectKind::kRenderbuffer);
  std::size_t single_bytes = 0;
  {
    Renderer single(caps(), flatTriangleScene(), flatSettings(1));
    EXPECT_EQ(single.msaaSamples(), 1);
    single_bytes = single.renderTargetBytes();
  }
  {
    Renderer multi(caps(), flatTriangleScene(), flatSettings(4));
    EXPECT_EQ(multi.msaaSamples(), 4);
    // Colour and depth renderbuffers of the samples replace the resolved target's depth.
    EXPECT_EQ(liveGlObjects(GlObjectKind::kRenderbuffer), before + 2);
    const std::size_t pixels = static_cast<std::size_t>(kWidth) * kHeight;
    EXPECT_EQ(multi.renderTargetBytes(), single_bytes - pixels * 4 + pixels * 4 * (4 + 4));
    multi.renderFrame();
  }
  EXPECT_EQ(liveGlObjects(GlObjectKind::kRenderbuffer), before);
}

TEST_F(MsaaTest, MoreThanGlMaxSamplesIsLoweredWithAWarning) {
  const int too_many = caps().max_samples * 2;
  const int best = caps().rgba8_sample_counts.empty() ? 1 : caps().rgba8_sample_counts.back();
  // In the resolver's context step, for a --msaa the board fit could not see.
  SettingsOverrides overrides;
  overrides.msaa_samples = too_many;
  SetupRequest request;
  request.overrides = overrides;
  const ContextSetup setup =
      resolveForContext(resolveBeforeContext(request), request, caps(), nullptr);
  EXPECT_EQ(setup.settings.msaa_samples, best);
  const std::string expected = "--msaa " + std::to_string(too_many) + " lowered to " +
                               std::to_string(best) + ": RGBA8 renderbuffers take ";
  ASSERT_FALSE(setup.warnings.empty());
  EXPECT_EQ(setup.warnings.back().rfind(expected, 0), 0u) << setup.warnings.back();
  EXPECT_NE(
      setup.warnings.back().find("(GL_MAX_SAMPLES " + std::to_string(caps().max_samples) + ")"),
      std::string::npos)
      << setup.warnings.back();
  // A renderer handed unfitted settings lowers them the same way and says so.
  Renderer renderer(caps(), flatTriangleScene(), flatSettings(too_many));
  EXPECT_EQ(renderer.msaaSamples(), best);
  ASSERT_EQ(renderer.warnings().size(), 1u);
  EXPECT_NE(renderer.warnings()[0].find(std::to_string(too_many) + " samples asked for"),
            std::string::npos)
      << renderer.warnings()[0];
}

TEST_F(MsaaTest, AMultisampleFramebufferTheContextRefusesSaysWhyAndIsEmpty) {
  // Past GL_MAX_SAMPLES glRenderbufferStorageMultisample fails (GL_INVALID_OPERATION in
  // GLES 3.0, GL_INVALID_VALUE in desktop GL): an empty object and the call and error by name,
  // so the renderer can fall back to one sample instead of failing.
  const int before = liveGlObjects();
  std::string error;
  const MultisampleFramebuffer refused = MultisampleFramebuffer::create(
      kWidth, kHeight, GL_RGBA8, caps().max_samples + 1, "test image", &error);
  EXPECT_FALSE(refused);
  EXPECT_EQ(refused.samples(), 0);
  EXPECT_EQ(error.rfind("glRenderbufferStorageMultisample(test image colour, ", 0), 0u) << error;
  EXPECT_TRUE(error.find("GL_INVALID_OPERATION") != std::string::npos ||
              error.find("GL_INVALID_VALUE") != std::string::npos)
      << error;
  EXPECT_EQ(liveGlObjects(), before);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_F(MsaaTest, ARendererWhoseSamplesTheContextRefusesFallsBackToOneWithAWarning) {
  // Capabilities that claim a count past GL_MAX_SAMPLES (a driver whose format query and
  // limit disagree): the allocation fails, and the renderer says so and renders with one sample.
  GlCapabilities claimed = caps();
  const int impossible = caps().max_samples * 2;
  claimed.rgba8_sample_counts = {impossible};
  Renderer renderer(claimed, flatTriangleScene(), flatSettings(impossible));
  EXPECT_EQ(renderer.msaaSamples(), 1);
  ASSERT_EQ(renderer.warnings().size(), 1u);
  const std::string& w = renderer.warnings()[0];
  EXPECT_EQ(w.rfind("final image: " + std::to_string(impossible) +
                        "x MSAA unavailable "
                        "(glRenderbufferStorageMultisample(",
                    0),
            0u)
      << w;
  EXPECT_NE(w.find("): using 1 sample"), std::string::npos) << w;
  renderer.renderFrame();
  EXPECT_EQ(renderer.finalImageRgba8(), renderFlat(caps(), 1).image);
}

TEST_F(MsaaTest, BlitOfTheResolvedImageEqualsItsReadBack) {
  if (!supports(caps(), 4)) GTEST_SKIP() << caps().renderer << " has no 4x RGBA8 renderbuffers";
  Renderer renderer(caps(), flatTriangleScene(), flatSettings(4));
  renderer.renderFrame();
  const std::vector<std::uint8_t> read_back = renderer.finalImageRgba8();
  RenderTarget screen(kWidth, kHeight, formats::kRgba8, DepthAttachment::kNone, "test screen");
  renderer.blitFinalImage(screen.framebuffer(), kWidth, kHeight);
  EXPECT_EQ(flipRows(screen.readRgba8(), kWidth, kHeight, 4), read_back);
  // The blit carries the resolved edges: besides background and surface, the shares 1/4, 1/2
  // and 3/4 of one sample count.
  std::set<std::uint8_t> reds;
  for (std::size_t i = 0; i < read_back.size(); i += 4) reds.insert(read_back[i]);
  EXPECT_GE(reds.size(), 5u);
}

// --- chart_fill -----------------------------------------------------------------------------

constexpr int kLightMap = 64;

std::optional<double> chartFillOf(const GlCapabilities& caps, Mesh mesh, bool cull) {
  Scene scene;
  scene.objects.push_back(test::skinObject(std::move(mesh)));
  scene.lights = {test::light({0.0f, 0.0f, 1.0f}, 1.0f)};
  scene.camera.position = {0.0f, 0.0f, 0.6f};
  RenderSettings s;
  s.width = 64;
  s.height = 48;
  s.light_map_size = kLightMap;
  s.blur_passes = 1;
  s.shadow_map_size = 256;
  s.dilation = true;
  s.dilation_texels = 4;
  s.cull = cull;
  Renderer renderer(caps, scene, s);
  return renderer.chartFill();
}

TEST_F(MsaaTest, ChartFillOfASquareChartIsItsAreaPlusTheDilationRing) {
  // UVs [0.25, 0.75]^2 on a 64-texel map: the chart's edges lie on texel boundaries 16 and 48,
  // half a texel from every texel centre, so rasterization decides each texel without a tie:
  // 32 x 32 chart texels, and the ring (Chebyshev distance <= 4) makes a 40 x 40 square.
  // The tolerance is therefore zero texels.
  for (bool cull : {false, true}) {
    const std::optional<double> fill =
        chartFillOf(caps(), test::makeQuad(0.2f, 0.0f, 0.25f, 0.75f), cull);
    ASSERT_TRUE(fill.has_value());
    EXPECT_DOUBLE_EQ(*fill, 40.0 * 40.0 / (kLightMap * kLightMap)) << "cull " << cull;
  }
}

TEST_F(MsaaTest, ChartFillOfATriangleChartIsItsDilatedArea) {
  // The lower-left half of the same square: a right triangle with legs a = 32 texels. Dilated
  // by r = 4 texels in Chebyshev distance (a square of side 2r), a convex chart's area grows to
  // A + r * sum over edges of (|du| + |dv|) + 4 r^2 = 512 + 4 * 128 + 64 = 1088 texels.
  // Rasterized, the hypotenuse runs through texel centres (u + v = 32 at half-integers), where
  // the tie rule may take or leave one texel per row: at most a + 2r = 40 rows of the dilated
  // diagonal, so the tolerance is 40 texels.
  Mesh mesh = test::makeQuad(0.2f, 0.0f, 0.25f, 0.75f);
  mesh.indices = {0, 1, 3};
  const std::optional<double> fill = chartFillOf(caps(), mesh, false);
  ASSERT_TRUE(fill.has_value());
  const double texels = *fill * kLightMap * kLightMap;
  EXPECT_NEAR(texels, 1088.0, 40.0);
}

TEST_F(MsaaTest, NoChartFillWithoutAStretchMap) {
  Scene scene = flatTriangleScene();
  EXPECT_FALSE(Renderer(caps(), scene, flatSettings(1)).chartFill().has_value());  // plain
}

}  // namespace
}  // namespace skin
