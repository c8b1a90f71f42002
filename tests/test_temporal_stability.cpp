// Temporal stability (issue 16): a slow orbit and a slow turn of the key light change each frame
// by what the motion explains and not more; two frames of the same pose are the same frame.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "bench/bench_temporal.hpp"
#include "bench/temporal_metrics.hpp"
#include "gl_test_env.hpp"
#include "render/camera_rig.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"

namespace skin {
namespace {

// --- The measure itself, on hand-made images -------------------------------------------------

std::vector<float> constantImage(int width, int height, float r, float g, float b) {
  std::vector<float> image;
  for (int i = 0; i < width * height; ++i) image.insert(image.end(), {r, g, b});
  return image;
}

TEST(TemporalMetrics, AChangeTheReferenceAlsoHasIsExplained) {
  // Both brighten by the same amount each frame: all of the change is the motion's.
  std::vector<std::vector<float>> test, reference;
  for (int k = 0; k < 4; ++k) {
    test.push_back(constantImage(4, 3, 0.5f + 0.1f * k, 0.4f, 0.3f));
    reference.push_back(constantImage(4, 3, 0.6f + 0.1f * k, 0.4f, 0.3f));  // brighter, alike
  }
  const TemporalErrors e =
      temporalErrors(test, reference, {std::vector<std::uint8_t>(12, 1)}, 4, 3);
  EXPECT_EQ(e.pairs, 3);
  EXPECT_EQ(e.samples, 3u * 12u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(e.rms_relative[c], 0.0, 1e-6);
    EXPECT_NEAR(e.flicker_rms_relative[c], 0.0, 1e-6);
  }
  EXPECT_NEAR(e.motion_rms_relative[0], 0.1 / 0.65, 1e-5);  // mean red over the pairs: 0.65
}

TEST(TemporalMetrics, AFlickerOfEpsilonGivesTwoEpsilonOverTheMean) {
  // The test alternates ±ε around a still reference: every ΔΔ is ±2ε, every flicker ±4ε.
  const float eps = 0.01f;
  std::vector<std::vector<float>> test, reference;
  for (int k = 0; k < 5; ++k) {
    const float sign = k % 2 ? 1.0f : -1.0f;
    test.push_back(constantImage(3, 3, 0.5f + sign * eps, 0.25f, 0.5f));
    reference.push_back(constantImage(3, 3, 0.5f, 0.25f, 0.5f));
  }
  // Only the centre pixel counts; the others flicker twice as much in red.
  std::vector<std::uint8_t> mask(9, 0);
  mask[4] = 1;
  for (int k = 0; k < 5; ++k) {
    for (int i : {0, 1, 2, 3, 5, 6, 7, 8}) test[k][3 * i] += (k % 2 ? 1.0f : -1.0f) * eps;
  }
  const TemporalErrors e = temporalErrors(test, reference, {mask}, 3, 3);
  EXPECT_EQ(e.samples, 4u);
  EXPECT_NEAR(e.mean_radiance[0], 0.5, 1e-6);
  EXPECT_NEAR(e.rms_relative[0], 2.0 * eps / 0.5, 1e-5);
  EXPECT_NEAR(e.p99_relative[0], 2.0 * eps / 0.5, 1e-5);
  EXPECT_NEAR(e.flicker_rms_relative[0], 4.0 * eps / 0.5, 1e-5);
  EXPECT_NEAR(e.rms_relative[1], 0.0, 1e-7);
}

TEST(TemporalMetrics, RefusesSequencesThatDoNotMatch) {
  const std::vector<std::vector<float>> two = {constantImage(2, 2, 0, 0, 0),
                                               constantImage(2, 2, 0, 0, 0)};
  const std::vector<std::vector<float>> one = {constantImage(2, 2, 0, 0, 0)};
  const std::vector<std::vector<std::uint8_t>> mask = {std::vector<std::uint8_t>(4, 1)};
  EXPECT_THROW(temporalErrors(two, one, mask, 2, 2), std::invalid_argument);
  EXPECT_THROW(temporalErrors(two, two, mask, 3, 2), std::invalid_argument);
  EXPECT_THROW(temporalErrors(one, one, mask, 2, 2), std::invalid_argument);
}

// --- Whole frames on a real context -----------------------------------------------------------

Scene smallHead() {
  return makeDefaultHeadScene({24, 128, 64, true});
}

// generic-mesa's medium (2 passes x 8 taps, shadow map 2x the light map) at a quarter of its
// light-map and shadow-map sizes, so the 4x reference is medium's own sizes.
RenderSettings smallMedium() {
  RenderSettings s;
  s.width = 200;
  s.height = 150;
  s.light_map_size = 256;
  s.blur_passes = 2;
  s.poisson_taps = 8;
  s.shadow_map_size = 512;
  s.msaa_samples = 1;
  s.lod_medium_distance_m = 2.0f;
  s.lod_far_distance_m = 6.0f;
  s.lod_medium_blur_passes = 1;
  return s;
}

class TemporalStability : public test::GlTest {};

bool sameKernels(const std::vector<BlurPassKernel>& a, const std::vector<BlurPassKernel>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].taps != b[i].taps || a[i].weights != b[i].weights ||
        a[i].radius_mm != b[i].radius_mm) {
      return false;
    }
  }
  return true;
}

TEST_F(TemporalStability, TheSamePoseTwiceIsTheSameFrame) {
  // The Poisson pattern, the plan and every pass are functions of the pose alone: nothing
  // rotates or jitters per frame.
  Renderer renderer(caps(), smallHead(), smallMedium());
  const Camera camera = renderer.camera();
  renderer.renderFrame();
  const std::vector<BlurPassKernel> kernels = renderer.blurKernels();
  const std::string plan = renderer.plan().describe();
  const std::vector<float> image = renderer.finalImageLinear(false);
  const auto shadow = renderer.shadowMapReadback();
  ASSERT_TRUE(shadow.has_value());
  renderer.setCamera(camera);
  renderer.setLights(renderer.lights());  // forces a refresh: every pass runs again
  renderer.renderFrame();
  EXPECT_TRUE(sameKernels(kernels, renderer.blurKernels()));
  EXPECT_EQ(plan, renderer.plan().describe());
  EXPECT_TRUE(image == renderer.finalImageLinear(false));
  EXPECT_TRUE(shadow->depth == renderer.shadowMapReadback()->depth);
}

TEST_F(TemporalStability, AnOrbitLeavesTheShadowMapAlone) {
  // The shadow map's fit depends on the light and the head only: a moving camera must not
  // move its texels.
  Renderer renderer(caps(), smallHead(), smallMedium());
  renderer.renderFrame();
  const std::vector<float> before = renderer.shadowMapReadback()->depth;
  OrbitCamera orbit = orbitOf(renderer.camera(), renderer.headCenter());
  orbit.orbit_deg += 0.5;
  renderer.setCamera(orbitCameraAround(renderer.headCenter(), renderer.headRadius(), orbit));
  renderer.renderFrame();
  EXPECT_TRUE(before == renderer.shadowMapReadback()->depth);
}

void print(const char* what, const TemporalErrors& e) {
  std::cout << what << ": rms% r/g/b " << 100 * e.rms_relative[0] << " / "
            << 100 * e.rms_relative[1] << " / " << 100 * e.rms_relative[2] << ", p99% "
            << 100 * e.p99_relative[0] << " / " << 100 * e.p99_relative[1] << " / "
            << 100 * e.p99_relative[2] << ", flicker% " << 100 * e.flicker_rms_relative[0] << " / "
            << 100 * e.flicker_rms_relative[1] << " / " << 100 * e.flicker_rms_relative[2]
            << ", own flicker% test " << 100 * e.test_flicker_rms_relative[0] << " ref "
            << 100 * e.reference_flicker_rms_relative[0] << ", motion% "
            << 100 * e.motion_rms_relative[0] << ", " << e.samples << " samples\n";
}

// The bound, for medium's passes and taps at 0.5 degrees a frame (4 frame pairs, 200x150,
// against 4x finer light and shadow maps): red's unexplained change under 2% of the mean skin
// radiance on the orbit and 1.25% on the light turn, its 99th percentile under 8% and 4.2%.
// Measured (llvmpipe, EGL and OSMesa alike to 6 digits): 1.57% / 0.97%, p99 6.23% / 3.23%.
// The ~25% margin is for other Mesa versions' rasterization and rounding; the measure itself
// is deterministic (TheSamePoseTwiceIsTheSameFrame).
TEST_F(TemporalStability, SlowOrbitAndLightTurnStayWithinTheBound) {
  TemporalOptions options;
  options.frames = 5;
  struct Bound {
    TemporalMotion motion;
    double rms_red, p99_red;
  };
  for (const Bound& bound : {Bound{TemporalMotion::kCameraOrbit, 0.02, 0.08},
                             Bound{TemporalMotion::kLightRotation, 0.0125, 0.042}}) {
    const TemporalMeasure m =
        measureTemporalStability(caps(), smallHead(), smallMedium(), bound.motion, options);
    print(temporalMotionName(bound.motion), m.errors);
    ASSERT_GT(m.errors.samples, 20000u);  // the face, not a few pixels of it
    EXPECT_LT(m.errors.rms_relative[0], bound.rms_red) << temporalMotionName(bound.motion);
    EXPECT_LT(m.errors.p99_relative[0], bound.p99_red) << temporalMotionName(bound.motion);
    // The motion itself changes more than is left unexplained, or the measure says nothing.
    EXPECT_GT(m.errors.motion_rms_relative[0], m.errors.rms_relative[0] * 0.5);
  }
}

}  // namespace
}  // namespace skin
