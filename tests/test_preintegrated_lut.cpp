// Penner & Borshukov's pre-integrated skin LUT, from the same six Gaussians as the blur: flat
// skin gives back Lambert, wrap grows with curvature, red reaches farther than blue, and every
// texel is a fraction of the light that arrived.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "passes/preintegrated_lut.hpp"

namespace skin {
namespace {

constexpr double kPi = 3.14159265358979323846;

const PreintegratedLut& lut() {
  static const PreintegratedLut table = buildPreintegratedLut();
  return table;
}

TEST(PreintegratedLut, HasTheRequestedShapeAndRowMapping) {
  EXPECT_EQ(lut().width, 128);
  EXPECT_EQ(lut().height, 64);
  EXPECT_EQ(lut().rgba.size(), 128u * 64u * 4u);
  EXPECT_DOUBLE_EQ(lut().curvatureAt(0), 1.0 / 100.0);  // flattest row: r = 100 mm
  EXPECT_DOUBLE_EQ(lut().curvatureAt(63), 1.0);         // most curved row: r = 1 mm
  EXPECT_NEAR(lut().nDotLAt(0), -1.0 + 1.0 / 128.0, 1e-12);
  EXPECT_NEAR(lut().nDotLAt(127), 1.0 - 1.0 / 128.0, 1e-12);
}

TEST(PreintegratedLut, FlatSkinGivesBackLambert) {
  // r → ∞: the profile is a delta on the scale of the ring, D(θ) = max(cos θ, 0).
  for (int deg = 0; deg <= 180; deg += 5) {
    const double c = std::cos(deg * kPi / 180.0);
    const glm::dvec3 d = preintegratedDiffuse(c, 1e5);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(d[ch], std::max(c, 0.0), 2e-4) << deg << " " << ch;
  }
  // The table's flattest row (r = 100 mm) is within 2% of Lambert everywhere.
  for (int x = 0; x < lut().width; ++x) {
    const glm::vec3 t = lut().texel(x, 0);
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(t[ch], std::max(lut().nDotLAt(x), 0.0), 0.02) << x << " " << ch;
    }
  }
}

TEST(PreintegratedLut, EveryChannelIsAFractionOfTheLight) {
  for (float v : lut().rgba) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
  }
}

TEST(PreintegratedLut, MonotoneInTheAngle) {
  // More light never arrives when the light turns away: D grows with N·L along every row.
  for (int y = 0; y < lut().height; ++y) {
    for (int x = 1; x < lut().width; ++x) {
      const glm::vec3 a = lut().texel(x - 1, y), b = lut().texel(x, y);
      for (int ch = 0; ch < 3; ++ch) ASSERT_LE(a[ch], b[ch] + 1e-6f) << x << " " << y << " " << ch;
    }
  }
}

TEST(PreintegratedLut, RedScattersWiderThanBlue) {
  // At the terminator (θ = 90°) only light that travelled round the ring arrives: red, with
  // the widest Gaussians, brings more of it than blue on every row.
  for (int y = 0; y < lut().height; ++y) {
    const double r_mm = 1.0 / lut().curvatureAt(y);
    const glm::dvec3 d = preintegratedDiffuse(0.0, r_mm);
    EXPECT_GT(d.r, d.b) << "r = " << r_mm << " mm";
    EXPECT_GT(d.r, d.g) << "r = " << r_mm << " mm";
  }
  // On a 2 mm ring (a nostril's rim) red brings more than twice blue's light to the
  // terminator (0.047 against 0.021 when this was written).
  const glm::dvec3 rim = preintegratedDiffuse(0.0, 2.0);
  EXPECT_GT(rim.r, 2.0 * rim.b);
}

TEST(PreintegratedLut, CurvedSkinLightsPastTheTerminator) {
  // Behind the terminator (N·L = −0.2) a 1 mm ring (an ear's rim) still gets red light
  // (0.039 when this was written); flat skin gets none.
  EXPECT_GT(preintegratedDiffuse(-0.2, 1.0).r, 0.02);
  EXPECT_LT(preintegratedDiffuse(-0.2, 1e5).r, 1e-6);
  // Wrap grows with curvature.
  EXPECT_GT(preintegratedDiffuse(0.0, 2.0).r, preintegratedDiffuse(0.0, 20.0).r);
}

TEST(PreintegratedLut, IntegrationHasConverged) {
  // Four times the points changes no texel by more than a thousandth.
  for (double r : {1.0, 3.0, 10.0, 100.0}) {
    for (double nl : {-0.5, -0.1, 0.0, 0.3, 1.0}) {
      const glm::dvec3 a = preintegratedDiffuse(nl, r, 256), b = preintegratedDiffuse(nl, r, 1024);
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(a[ch], b[ch], 1e-3) << r << " " << nl;
    }
  }
}

TEST(PreintegratedLut, EncodesToRgba8AndHalfFloat) {
  const std::vector<std::uint8_t> bytes = lut().toRgba8();
  const std::vector<std::uint16_t> halves = lut().toRgba16f();
  ASSERT_EQ(bytes.size(), lut().rgba.size());
  ASSERT_EQ(halves.size(), lut().rgba.size());
  const std::size_t last = lut().rgba.size() - 4;  // the last texel: r = 1 mm, N·L ≈ 1
  EXPECT_EQ(bytes[3], 255);                        // alpha
  EXPECT_EQ(halves[3], 0x3c00);                    // 1.0
  EXPECT_EQ(bytes[last], std::lround(lut().rgba[last] * 255.0f));
}

TEST(PreintegratedLut, HalfFloatRoundsToNearestEven) {
  EXPECT_EQ(floatToHalf(0.0f), 0x0000);
  EXPECT_EQ(floatToHalf(-0.0f), 0x8000);
  EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
  EXPECT_EQ(floatToHalf(0.5f), 0x3800);
  EXPECT_EQ(floatToHalf(-2.0f), 0xc000);
  EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);                             // largest half
  EXPECT_EQ(floatToHalf(1e6f), 0x7c00);                                 // overflow to +Inf
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -24)), 0x0001);                // smallest subnormal
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -26)), 0x0000);                // below half of it: zero
  EXPECT_EQ(floatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3c00);         // tie: to even
  EXPECT_EQ(floatToHalf(1.0f + 3.0f * std::ldexp(1.0f, -11)), 0x3c02);  // tie: to even
  EXPECT_EQ(floatToHalf(std::nanf("")) & 0x7c00, 0x7c00);
  EXPECT_NE(floatToHalf(std::nanf("")) & 0x03ff, 0);
}

TEST(PreintegratedLut, RefusesBadOptions) {
  PreintegratedLutOptions o;
  o.nl_size = 1;
  EXPECT_THROW(buildPreintegratedLut(o), std::invalid_argument);
  o = {};
  o.min_radius_mm = 0.0;
  EXPECT_THROW(buildPreintegratedLut(o), std::invalid_argument);
  o = {};
  o.max_radius_mm = 0.5;  // below min_radius_mm
  EXPECT_THROW(buildPreintegratedLut(o), std::invalid_argument);
}

}  // namespace
}  // namespace skin
