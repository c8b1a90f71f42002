// The one CPU tone map and sRGB transfer function (the final pass's, shaders_es/final.frag), by
// hand: identity to 0.8 then a shoulder below 1, and sRGB's two pieces meeting at 0.0031308.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "base/image_io.hpp"
#include "base/tone_map.hpp"

namespace skin {
namespace {

TEST(ToneMap, IdentityUpTo0_8ThenAShoulderBelowOne) {
  EXPECT_DOUBLE_EQ(toneMap(0.5), 0.5);
  EXPECT_DOUBLE_EQ(toneMap(0.8), 0.8);
  // By hand: 0.8 + 0.2 · (1 − e^−1) at 1.0.
  EXPECT_NEAR(toneMap(1.0), 0.8 + 0.2 * (1.0 - std::exp(-1.0)), 1e-15);
  EXPECT_LT(toneMap(2.0), 1.0);
  EXPECT_GT(toneMap(2.0), 0.999);  // 0.8 + 0.2 · (1 − e^−6)
  EXPECT_LE(toneMap(100.0), 1.0);
}

TEST(Srgb, EncodeClampsAndMatchesTheStandardsTwoPieces) {
  EXPECT_DOUBLE_EQ(srgbEncode(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(srgbEncode(2.0), 1.0);
  EXPECT_NEAR(srgbEncode(0.001), 0.01292, 1e-12);
  EXPECT_NEAR(srgbEncode(0.5), 0.735356983, 1e-8);  // 1.055 · 0.5^(1/2.4) − 0.055
  for (double c = 0.0; c <= 1.0; c += 1.0 / 64) {
    EXPECT_NEAR(srgbDecode(srgbEncode(c)), c, 1e-12) << c;
  }
}

TEST(ToneMap, FloatAndDoubleAreTheSameFormula) {
  for (float x = 0.0f; x < 4.0f; x += 0.01f) {
    EXPECT_NEAR(toneMap(x), toneMap(static_cast<double>(x)), 1e-6) << x;
    EXPECT_NEAR(srgbEncode(x), srgbEncode(static_cast<double>(x)), 1e-6) << x;
    EXPECT_NEAR(srgbDecode(x / 4.0f), srgbDecode(static_cast<double>(x / 4.0f)), 1e-6) << x;
  }
}

TEST(ToneMap, DisplayBytesAreToneMappedSrgbWithOpaqueAlpha) {
  const std::vector<std::uint8_t> bytes = linearToDisplayRgba8({0.0f, 0.25f, 2.0f, 0.3f}, 2.0f);
  ASSERT_EQ(bytes.size(), 4u);
  EXPECT_EQ(bytes[0], 0);
  EXPECT_EQ(bytes[1], std::lround(srgbEncode(0.5f) * 255.0f));
  EXPECT_EQ(bytes[2], std::lround(srgbEncode(toneMap(4.0f)) * 255.0f));
  EXPECT_EQ(bytes[3], 255);
}

}  // namespace
}  // namespace skin
