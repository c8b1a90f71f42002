// The frame plan is a value: which passes run, in which order, at which sizes.
#include <gtest/gtest.h>

#include "render/frame_plan.hpp"

namespace skin {
namespace {

SceneSummary headWithKeyLight() {
  return {1, 1, true};
}

TEST(FramePlan, TextureSpaceRunsShadowIrradianceBlursFinal) {
  RenderSettings s;
  s.blur_passes = 3;
  const FramePlan plan = planFrame(headWithKeyLight(), s);
  ASSERT_EQ(plan.passes.size(), 6u);
  EXPECT_EQ(plan.passes[0].kind, PassKind::kShadow);
  EXPECT_EQ(plan.passes[1].kind, PassKind::kIrradiance);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(plan.passes[2 + i].kind, PassKind::kBlur);
    EXPECT_EQ(plan.passes[2 + i].blur_index, i);
  }
  EXPECT_EQ(plan.passes[5].kind, PassKind::kFinal);
  EXPECT_EQ(plan.passes[5].width, 800);
  EXPECT_EQ(plan.light_map_size, 1024);
}

TEST(FramePlan, OnlyTheFirstBlurPassDilates) {
  RenderSettings s;
  s.blur_passes = 4;
  const FramePlan plan = planFrame(headWithKeyLight(), s);
  EXPECT_GT(plan.passes[2].dilate_texels, 0);
  for (int i = 3; i < 6; ++i) EXPECT_EQ(plan.passes[i].dilate_texels, 0);
  s.dilation = false;
  EXPECT_EQ(planFrame(headWithKeyLight(), s).passes[2].dilate_texels, 0);
}

TEST(FramePlan, PlainNeedsNoLightMap) {
  RenderSettings s;
  s.technique = Technique::kPlain;
  const FramePlan plan = planFrame(headWithKeyLight(), s);
  EXPECT_EQ(plan.light_map_size, 0);
  EXPECT_EQ(plan.count(PassKind::kIrradiance), 0);
  EXPECT_EQ(plan.count(PassKind::kBlur), 0);
  EXPECT_EQ(plan.count(PassKind::kShadow), 1);
}

TEST(FramePlan, NoShadowCasterNoShadowMap) {
  RenderSettings s;
  const FramePlan plan = planFrame({1, 1, false}, s);
  EXPECT_EQ(plan.count(PassKind::kShadow), 0);
  EXPECT_EQ(plan.shadow_map_size, 0);
  EXPECT_NE(plan.describe().find("no shadow-casting light"), std::string::npos);
}

TEST(FramePlan, NoSkinNoTextureSpacePasses) {
  RenderSettings s;
  const FramePlan plan = planFrame({0, 2, true}, s);
  EXPECT_EQ(plan.count(PassKind::kIrradiance), 0);
  EXPECT_EQ(plan.light_map_size, 0);
}

TEST(FramePlan, ZeroBlurPassesSaysSo) {
  RenderSettings s;
  s.blur_passes = 0;
  const FramePlan plan = planFrame(headWithKeyLight(), s);
  EXPECT_EQ(plan.count(PassKind::kBlur), 0);
  EXPECT_NE(plan.describe().find("no blur"), std::string::npos);
}

}  // namespace
}  // namespace skin
