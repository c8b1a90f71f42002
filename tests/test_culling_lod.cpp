// Pay only for what the frame needs: texture-space early-z culling, distance LOD with reuse of
// the previous light map, and render targets that do not grow.
#include <gtest/gtest.h>

#include <cmath>

#include "gl_test_env.hpp"
#include "render/camera_rig.hpp"
#include "render/renderer.hpp"
#include "render/view_culling.hpp"
#include "scene/default_head.hpp"

namespace skin {
namespace {

RenderSettings settings(bool cull) {
  RenderSettings s;
  s.width = 200;
  s.height = 120;
  s.light_map_size = 256;
  s.blur_passes = 3;
  s.shadow_map_size = 512;
  s.cull = cull;
  s.lod_medium_distance_m = 1.5f;
  s.lod_far_distance_m = 4.0f;
  s.lod_medium_blur_passes = 1;
  s.lod_hysteresis = 0.1f;
  return s;
}

Scene head() {
  return makeDefaultHeadScene({24, 128, 64, false});
}

std::vector<std::string> passNames(const FrameStats& stats) {
  std::vector<std::string> names;
  for (const auto& p : stats.passes) names.push_back(p.pass);
  return names;
}

int count(const FrameStats& stats, const std::string& name) {
  int n = 0;
  for (const auto& p : stats.passes) n += p.pass == name;
  return n;
}

class CullingTest : public test::GlTest {
 protected:
  // The camera distance at which this head looks as big as the LOD's reference head at
  // `equivalent_m` (thresholds are in those equivalent metres, and the equivalent distance is
  // proportional to the real one), so the test follows the head's size instead of assuming it.
  static double distanceFor(const Renderer& r, double equivalent_m) {
    return equivalent_m / equivalentDistance(1.0, r.headRadius(),
                                             static_cast<double>(r.camera().vertical_fov_deg));
  }
  void place(Renderer& r, double distance, double orbit_deg, bool look_away = false) {
    OrbitCamera orbit;
    orbit.distance_m = distance;
    orbit.orbit_deg = orbit_deg;
    orbit.look_away = look_away;
    r.setCamera(orbitCameraAround(r.headCenter(), r.headRadius(), orbit));
  }
};

TEST_F(CullingTest, HeadBehindTheCameraRunsNoTextureSpaceShading) {
  Renderer r(caps(), head(), settings(true));
  place(r, 0.6, 0.0, /*look_away=*/true);
  const FrameStats stats = r.renderFrame();
  EXPECT_TRUE(stats.frustum_culled);
  EXPECT_EQ(count(stats, "irradiance"), 0);
  EXPECT_EQ(count(stats, "blur"), 0);
  EXPECT_EQ(count(stats, "shadow"), 0);
  EXPECT_EQ(stats.texel_fraction, 0.0);
  // The mask read back agrees: not one chart texel would be shaded.
  EXPECT_EQ(r.cullMaskCoverage(), 0.0);
}

TEST_F(CullingTest, FrontViewKeepsAboutTheFrontHalfAndTheMaskAgreesWithTheStats) {
  Renderer r(caps(), head(), settings(true));
  place(r, 0.6, 0.0);
  const FrameStats stats = r.renderFrame();
  EXPECT_EQ(count(stats, "cull"), 1);
  EXPECT_GT(stats.texel_fraction, 0.3);
  EXPECT_LT(stats.texel_fraction, 0.7);
  EXPECT_NEAR(r.cullMaskCoverage(), stats.texel_fraction, 0.05);
}

struct ImageAgreement {
  double mean_levels = 0.0;  // mean |culled - unculled| over every channel value
  int outliers = 0;          // channel values off by more than 6 levels
};

TEST_F(CullingTest, CulledAndUnculledFinalImagesAgree) {
  // Every texel visible in the final image was refreshed this frame, single-sampled and with
  // MSAA (whose samples reach the silhouette's thin triangles, shaded at the pixel centre: the
  // final pass reads the light map at centroid-interpolated UVs, and the cull keeps a triangle's
  // texels while its plane faces the camera, not only while its smooth normals do).
  auto agreement = [&](int msaa_samples, double orbit) {
    RenderSettings culled_settings = settings(true);
    RenderSettings full_settings = settings(false);
    culled_settings.msaa_samples = full_settings.msaa_samples = msaa_samples;
    Renderer culled(caps(), head(), culled_settings);
    Renderer full(caps(), head(), full_settings);
    place(culled, 0.6, orbit);
    place(full, 0.6, orbit);
    culled.renderFrame();
    full.renderFrame();
    const auto a = culled.finalImageRgba8();
    const auto b = full.finalImageRgba8();
    ImageAgreement result;
    double sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const int d = std::abs(a[i] - b[i]);
      sum += d;
      result.outliers += d > 6;
    }
    result.mean_levels = sum / a.size();
    return result;
  };
  // Bounds (llvmpipe, this head at 200x120, light map 256; worst of the three views):
  // single-sampled 1 outlier (14 at the side view before the plane test), mean 0.0006 levels;
  // 4x MSAA 63 outliers and mean 0.017 (133 and 0.039 before both changes). What MSAA still
  // shows is at the silhouette, darker when culled: the blur there misses light from texels past
  // the cull margin (a margin of 0.2 instead of 0.05 brings it to about 20, at the cost of the
  // texels it keeps).
  for (double orbit : {0.0, 90.0, 180.0}) {
    const ImageAgreement single = agreement(1, orbit);
    EXPECT_LT(single.mean_levels, 0.01) << "orbit " << orbit;
    EXPECT_LT(single.outliers, 5) << "orbit " << orbit;
    if (caps().max_samples < 4) continue;
    const ImageAgreement msaa = agreement(4, orbit);
    EXPECT_LT(msaa.mean_levels, 0.025) << "4x MSAA, orbit " << orbit;
    EXPECT_LT(msaa.outliers, 80) << "4x MSAA, orbit " << orbit;
  }
}

TEST_F(CullingTest, LodRunsTheConfiguredPassCountAtEachDistance) {
  Renderer r(caps(), head(), settings(true));
  place(r, 0.6, 0.0);
  EXPECT_EQ(count(r.renderFrame(), "blur"), 3);
  // Thresholds are in equivalent metres (the reference head's distance at the same projected
  // size): medium from 1.5, far from 4.0 (plus 10% hysteresis on the way out).
  place(r, distanceFor(r, 2.2), 0.0);
  FrameStats medium = r.renderFrame();
  EXPECT_EQ(medium.lod, LodLevel::kMedium);
  EXPECT_EQ(count(medium, "blur"), 1);
  place(r, distanceFor(r, 5.0), 0.0);  // far
  FrameStats first_far = r.renderFrame();
  EXPECT_EQ(first_far.lod, LodLevel::kFar);
  // The first far frame refreshes, without culling, so the light map it leaves is complete.
  EXPECT_FALSE(first_far.light_map_reused);
  EXPECT_EQ(count(first_far, "cull"), 0);
  EXPECT_EQ(first_far.texel_fraction, 1.0);
}

TEST_F(CullingTest, FarHeadsReuseTheLightMapByteForByteButSpecularFollowsTheCamera) {
  // Skin only: the eyes (role opaque) are shaded directly, so a scene with them redraws the
  // shadow map for them every frame (checked below).
  Renderer r(caps(), makeDefaultHeadScene({24, 128, 64, false, false}), settings(true));
  place(r, distanceFor(r, 5.0), 0.0);
  r.renderFrame();  // refresh
  const auto light_map = r.lightMapLinear();
  const auto image = r.finalImageRgba8();
  place(r, distanceFor(r, 5.0), 25.0);  // the camera moves, still far
  const FrameStats reused = r.renderFrame();
  EXPECT_TRUE(reused.light_map_reused);
  EXPECT_EQ(passNames(reused), std::vector<std::string>{"final"});
  EXPECT_EQ(r.lightMapLinear(), light_map);
  EXPECT_NE(r.finalImageRgba8(), image);

  Renderer with_eyes(caps(), head(), settings(true));
  place(with_eyes, distanceFor(with_eyes, 5.0), 0.0);
  with_eyes.renderFrame();
  place(with_eyes, distanceFor(with_eyes, 5.0), 25.0);
  const FrameStats eyes_reused = with_eyes.renderFrame();
  EXPECT_TRUE(eyes_reused.light_map_reused);
  EXPECT_EQ(passNames(eyes_reused), (std::vector<std::string>{"shadow", "final"}));
}

TEST_F(CullingTest, NewLightsRefreshEvenWhenFar) {
  Renderer r(caps(), head(), settings(true));
  place(r, distanceFor(r, 5.0), 0.0);
  r.renderFrame();
  EXPECT_TRUE(r.renderFrame().light_map_reused);
  auto lights = r.lights();
  lights[0].direction = glm::normalize(glm::vec3(0.6f, 0.3f, 0.7f));
  r.setLights(lights);
  const FrameStats after = r.renderFrame();
  EXPECT_FALSE(after.light_map_reused);
  EXPECT_EQ(count(after, "irradiance"), 1);
}

TEST_F(CullingTest, RenderTargetMemoryDoesNotGrowOverFrames) {
  Renderer r(caps(), makeDefaultHeadScene({16, 64, 32, true}), settings(true));
  place(r, 0.6, 0.0);
  r.renderFrame();
  const std::size_t bytes = r.renderTargetBytes();
  const int objects = liveGlObjects();
  for (int f = 0; f < 6; ++f) {
    place(r, 0.6 + f * 1.5, f * 40.0);
    r.renderFrame();
  }
  EXPECT_EQ(r.renderTargetBytes(), bytes);
  EXPECT_EQ(liveGlObjects(), objects);
}

}  // namespace
}  // namespace skin
