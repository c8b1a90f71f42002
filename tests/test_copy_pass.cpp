// The fetch-rate yardstick's 1-tap copy: one filtered tap at each texel's centre returns the
// texel exactly on power-of-two targets (every light map), in both light-map formats. On other
// sizes the centre's coordinate is a float rounding off (≈1e-6 texel), which the bilinear
// filter turns into a mix of a millionth of the neighbour: no longer bit-exact in fp16.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gl_test_env.hpp"
#include "passes/copy_pass.hpp"
#include "passes/preintegrated_lut.hpp"

namespace skin {
namespace {

class CopyPassTest : public test::GlTest {};

// Values each format stores exactly: multiples of 1/255 for RGBA8, fp16 numbers for RGBA16F
// (some above 1, as irradiance is).
std::vector<float> exactValues(int width, int height, bool half_float) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(0, 255);
  std::uniform_real_distribution<float> value(0.0f, 8.0f);
  std::vector<float> out(static_cast<std::size_t>(width) * height * 4);
  for (float& v : out) {
    if (half_float) {
      const std::uint16_t h = floatToHalf(value(rng));
      // Back to float: sign 0, normal numbers only in this range (or zero).
      const int e = (h >> 10) & 0x1f;
      const int m = h & 0x3ff;
      v = e == 0 ? std::ldexp(static_cast<float>(m), -24) : std::ldexp(1.0f + m / 1024.0f, e - 15);
    } else {
      v = level(rng) / 255.0f;
    }
  }
  return out;
}

// `tolerance` 0: bit-exact.
void expectCopy(const TextureFormat& format, int width, int height, float tolerance = 0.0f) {
  const bool half = format.internal_format == formats::kRgba16f.internal_format;
  const RenderTarget source(width, height, format, DepthAttachment::kNone, "copy source");
  const RenderTarget target(width, height, format, DepthAttachment::kNone, "copy target");
  const std::vector<float> values = exactValues(width, height, half);
  source.uploadRgbaFloat(values);
  const CopyPass copy(half);
  copy.run(source, target);
  const std::vector<float> back = target.readRgbaFloat();
  ASSERT_EQ(back.size(), values.size());
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::abs(back[i] - values[i]) > tolerance && wrong++ < 3) {
      ADD_FAILURE() << "texel " << i / 4 % width << "," << i / 4 / width << " channel " << i % 4
                    << ": " << back[i] << " != " << values[i];
    }
  }
  EXPECT_EQ(wrong, 0u) << format.name << " " << width << "x" << height;
}

TEST_F(CopyPassTest, CopiesRgba8Exactly) {
  expectCopy(formats::kRgba8, 64, 64);
  expectCopy(formats::kRgba8, 128, 32);
  expectCopy(formats::kRgba8, 37, 23);  // 8-bit: a millionth of a level rounds away
}

TEST_F(CopyPassTest, CopiesRgba16fExactly) {
  if (!caps().half_float_render_targets) GTEST_SKIP() << "RGBA16F is not colour-renderable here";
  expectCopy(formats::kRgba16f, 64, 64);
  expectCopy(formats::kRgba16f, 128, 32);
  // Neighbours differ by up to 8 here: 1e-6 of that is a few fp16 steps of a small value.
  expectCopy(formats::kRgba16f, 37, 23, 1e-4f);
}

TEST_F(CopyPassTest, RefusesTargetsOfAnotherSize) {
  const RenderTarget a(16, 16, formats::kRgba8, DepthAttachment::kNone, "a");
  const RenderTarget b(8, 16, formats::kRgba8, DepthAttachment::kNone, "b");
  const CopyPass copy(false);
  EXPECT_THROW(copy.run(a, b), GlError);
}

}  // namespace
}  // namespace skin
