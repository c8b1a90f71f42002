// The frame plan is a value: which passes run, in which order, at which sizes.
#include <gtest/gtest.h>

#include "render/frame_plan.hpp"

namespace skin {
namespace {

SceneSummary headWithKeyLight() {
  return {1, 1, 0, true};
}

TEST(FramePlan, TextureSpaceRunsShadowCullIrradianceBlursFinal) {
  RenderSettings s;
  s.blur_passes = 3;
  const FramePlan plan = planFrame(headWithKeyLight(), s, FrameView{});
  ASSERT_EQ(plan.passes.size(), 7u);
  EXPECT_EQ(plan.passes[0].kind, PassKind::kShadow);
  EXPECT_EQ(plan.passes[1].kind, PassKind::kCull);
  EXPECT_EQ(plan.passes[2].kind, PassKind::kIrradiance);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(plan.passes[3 + i].kind, PassKind::kBlur);
    EXPECT_EQ(plan.passes[3 + i].blur_index, i);
  }
  EXPECT_EQ(plan.passes[6].kind, PassKind::kFinal);
  EXPECT_EQ(plan.passes[6].width, 800);
  EXPECT_EQ(plan.light_map_size, 1024);
  s.cull = false;
  EXPECT_FALSE(planFrame(headWithKeyLight(), s, FrameView{}).has(PassKind::kCull));
}

TEST(FramePlan, OnlyTheFirstBlurPassDilates) {
  RenderSettings s;
  s.blur_passes = 4;
  s.cull = false;
  const FramePlan plan = planFrame(headWithKeyLight(), s, FrameView{});
  EXPECT_GT(plan.passes[2].dilate_texels, 0);
  for (int i = 3; i < 6; ++i) EXPECT_EQ(plan.passes[i].dilate_texels, 0);
  s.dilation = false;
  EXPECT_EQ(planFrame(headWithKeyLight(), s, FrameView{}).passes[2].dilate_texels, 0);
}

TEST(FramePlan, PlainNeedsNoLightMap) {
  RenderSettings s;
  s.technique = Technique::kPlain;
  const FramePlan plan = planFrame(headWithKeyLight(), s, FrameView{});
  EXPECT_EQ(plan.light_map_size, 0);
  EXPECT_EQ(plan.count(PassKind::kIrradiance), 0);
  EXPECT_EQ(plan.count(PassKind::kBlur), 0);
  EXPECT_EQ(plan.count(PassKind::kShadow), 1);
  EXPECT_EQ(plan.count(PassKind::kCull), 0);
}

TEST(FramePlan, NoShadowCasterNoShadowMap) {
  RenderSettings s;
  const FramePlan plan = planFrame({1, 1, 0, false}, s, FrameView{});
  EXPECT_EQ(plan.count(PassKind::kShadow), 0);
  EXPECT_EQ(plan.shadow_map_size, 0);
  EXPECT_NE(plan.describe().find("no shadow-casting light"), std::string::npos);
}

TEST(FramePlan, NoSkinNoTextureSpacePasses) {
  RenderSettings s;
  const FramePlan plan = planFrame({0, 2, 0, true}, s, FrameView{});
  EXPECT_EQ(plan.count(PassKind::kIrradiance), 0);
  EXPECT_EQ(plan.light_map_size, 0);
}

TEST(FramePlan, ZeroBlurPassesSaysSo) {
  RenderSettings s;
  s.blur_passes = 0;
  const FramePlan plan = planFrame(headWithKeyLight(), s, FrameView{});
  EXPECT_EQ(plan.count(PassKind::kBlur), 0);
  EXPECT_NE(plan.describe().find("no blur"), std::string::npos);
}

RenderSettings withLod() {
  RenderSettings s;
  s.blur_passes = 4;
  s.lod_medium_distance_m = 1.5f;
  s.lod_far_distance_m = 4.0f;
  s.lod_medium_blur_passes = 1;
  s.lod_hysteresis = 0.1f;
  return s;
}

TEST(Lod, ThresholdsPickTheLevel) {
  const RenderSettings s = withLod();
  EXPECT_EQ(selectLod(LodLevel::kNear, 1.0, s), LodLevel::kNear);
  EXPECT_EQ(selectLod(LodLevel::kNear, 2.0, s), LodLevel::kMedium);
  EXPECT_EQ(selectLod(LodLevel::kNear, 5.0, s), LodLevel::kFar);
}

TEST(Lod, HysteresisKeepsTheLevelNearAThreshold) {
  const RenderSettings s = withLod();
  // 1.6 m is past the 1.5 m threshold but inside its 10% band: coming from near, stay near.
  EXPECT_EQ(selectLod(LodLevel::kNear, 1.6, s), LodLevel::kNear);
  EXPECT_EQ(selectLod(LodLevel::kNear, 1.66, s), LodLevel::kMedium);
  // Coming back from medium, leave it only inside 1.35 m.
  EXPECT_EQ(selectLod(LodLevel::kMedium, 1.4, s), LodLevel::kMedium);
  EXPECT_EQ(selectLod(LodLevel::kMedium, 1.34, s), LodLevel::kNear);
  EXPECT_EQ(selectLod(LodLevel::kFar, 3.8, s), LodLevel::kFar);
  EXPECT_EQ(selectLod(LodLevel::kFar, 3.5, s), LodLevel::kMedium);
}

// A slow orbit at a constant distance: the equivalent distance sits on a threshold and wobbles
// by 0.1% (rounding, a kiosk's stand). The level, and the blur passes the plan runs, must not
// flip from one frame to the next — also for a board that asks for no hysteresis at all.
void expectNoFlipOnThreshold(const RenderSettings& s, double threshold_m) {
  const SceneSummary head = headWithKeyLight();
  for (LodLevel start : {LodLevel::kNear, LodLevel::kMedium, LodLevel::kFar}) {
    LodLevel lod = start;
    FrameView view;
    view.light_map_valid = true;
    view.refresh_forced = false;
    int blur_passes = -1;
    LodLevel first = lod;
    for (int frame = 0; frame < 40; ++frame) {
      const double jitter = frame % 2 ? 1.001 : 0.999;
      lod = selectLod(lod, threshold_m * jitter, s);
      if (frame == 0) first = lod;
      EXPECT_EQ(lod, first) << "threshold " << threshold_m << " m, frame " << frame
                            << ", hysteresis " << s.lod_hysteresis;
      view.lod = lod;
      const int blurs = planFrame(head, s, view).count(PassKind::kBlur);
      if (frame == 0) blur_passes = blurs;
      EXPECT_EQ(blurs, blur_passes) << "threshold " << threshold_m << " m, frame " << frame;
    }
  }
}

TEST(Lod, AThresholdStraddlingJitterNeverFlipsTheLevelOrThePassCount) {
  RenderSettings s = withLod();
  expectNoFlipOnThreshold(s, s.lod_medium_distance_m);
  expectNoFlipOnThreshold(s, s.lod_far_distance_m);
  s.lod_hysteresis = 0.0f;  // the board's minimum: the floor still holds the level
  expectNoFlipOnThreshold(s, s.lod_medium_distance_m);
  expectNoFlipOnThreshold(s, s.lod_far_distance_m);
  // The floor is small: 2% past a threshold still changes level.
  EXPECT_EQ(selectLod(LodLevel::kNear, 1.5 * (1.0 + 2 * kMinLodHysteresis), s), LodLevel::kMedium);
}

TEST(Lod, EquivalentDistanceIsTheReferenceHeadsDistanceAtTheSameProjectedSize) {
  // The reference head (0.12 m, 30 degrees) at 2 m is 2 m; twice as big a head at 4 m looks the
  // same; a lens of half the field of view makes it look twice as close.
  EXPECT_NEAR(equivalentDistance(2.0, 0.12, 30.0), 2.0, 1e-9);
  EXPECT_NEAR(equivalentDistance(4.0, 0.24, 30.0), 2.0, 1e-9);
  EXPECT_LT(equivalentDistance(2.0, 0.12, 15.0), 1.05);
}

TEST(Lod, MediumRunsFewerBlurPassesFarReusesTheLightMap) {
  const RenderSettings s = withLod();
  FrameView medium;
  medium.lod = LodLevel::kMedium;
  EXPECT_EQ(planFrame(headWithKeyLight(), s, medium).count(PassKind::kBlur), 1);
  FrameView far;
  far.lod = LodLevel::kFar;
  far.light_map_valid = true;
  far.refresh_forced = false;
  const FramePlan reuse = planFrame(headWithKeyLight(), s, far);
  EXPECT_TRUE(reuse.light_map_reused);
  EXPECT_FALSE(reuse.has(PassKind::kIrradiance));
  EXPECT_FALSE(reuse.has(PassKind::kShadow));  // the light map holds the shadows
  EXPECT_TRUE(reuse.has(PassKind::kFinal));
}

TEST(Lod, FirstFrameAndChangedLightsAlwaysRefresh) {
  const RenderSettings s = withLod();
  FrameView far;
  far.lod = LodLevel::kFar;
  far.light_map_valid = false;  // first frame
  EXPECT_TRUE(planFrame(headWithKeyLight(), s, far).has(PassKind::kIrradiance));
  far.light_map_valid = true;
  far.refresh_forced = true;  // lights changed
  EXPECT_TRUE(planFrame(headWithKeyLight(), s, far).has(PassKind::kIrradiance));
}

TEST(Culling, HeadOutsideTheFrustumRunsNoTextureSpacePass) {
  RenderSettings s;
  FrameView away;
  away.head_in_frustum = false;
  const FramePlan plan = planFrame(headWithKeyLight(), s, away);
  EXPECT_TRUE(plan.frustum_culled);
  for (PassKind k : {PassKind::kIrradiance, PassKind::kBlur, PassKind::kShadow}) {
    EXPECT_FALSE(plan.has(k)) << passName(k);
  }
  EXPECT_EQ(plan.count(PassKind::kCull), 1);  // only its depth clear: the mask says "nothing"
  EXPECT_TRUE(plan.has(PassKind::kFinal));
  s.cull = false;  // --no-cull: everything runs even for an invisible head
  EXPECT_TRUE(planFrame(headWithKeyLight(), s, away).has(PassKind::kIrradiance));
}

TEST(HairShadow, OnlyScenesWithHairGetTheHairPass) {
  RenderSettings s;
  EXPECT_FALSE(planFrame(headWithKeyLight(), s, FrameView{}).has(PassKind::kHairShadow));
  const SceneSummary with_hair{1, 2, 1, true};
  EXPECT_TRUE(planFrame(with_hair, s, FrameView{}).has(PassKind::kHairShadow));
  s.hair_shadows = false;  // a preset may turn them off
  EXPECT_FALSE(planFrame(with_hair, s, FrameView{}).has(PassKind::kHairShadow));
}

}  // namespace
}  // namespace skin
