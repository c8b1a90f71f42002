// Image error metrics over a mask: values a reader can work out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "reference/image_metrics.hpp"

namespace skin {
namespace {

std::vector<std::uint8_t> texturedImage(int w, int h, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(-20, 20);
  std::vector<std::uint8_t> image(static_cast<std::size_t>(w) * h * channels);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < channels; ++c) {
        const int v = c == 3 ? 255 : 60 + (x * 3 + y * 2 + c * 20) % 120 + noise(rng);
        image[(static_cast<std::size_t>(y) * w + x) * channels + c] = static_cast<std::uint8_t>(v);
      }
    }
  }
  return image;
}

TEST(ImageMetrics, IdenticalImagesHaveNoError) {
  const auto a = texturedImage(40, 30, 4, 1);
  const ImageErrors e = compareImages(a, a, 40, 30, 4);
  EXPECT_EQ(e.pixels, 40u * 30u);
  EXPECT_EQ(e.rmse, 0.0);
  EXPECT_EQ(e.max_abs_error, 0.0);
  EXPECT_EQ(e.psnr_db, std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(e.ssim, 1.0);
  EXPECT_EQ(e.ssim_pixels, 30u * 20u);  // centres whose 11x11 window fits
}

TEST(ImageMetrics, AConstantOffsetGivesItsRmseAndPsnr) {
  const auto a = texturedImage(40, 30, 3, 2);
  auto b = a;
  for (auto& v : b) v = static_cast<std::uint8_t>(v + 10);  // all values stay below 246
  const ImageErrors e = compareImages(a, b, 40, 30, 3);
  EXPECT_DOUBLE_EQ(e.rmse, 10.0);
  EXPECT_DOUBLE_EQ(e.max_abs_error, 10.0);
  EXPECT_NEAR(e.psnr_db, 20.0 * std::log10(25.5), 1e-12);  // 28.13 dB
  // A brightness shift leaves structure intact: SSIM's luminance term alone drops a little.
  EXPECT_LT(e.ssim, 1.0);
  EXPECT_GT(e.ssim, 0.95);
}

TEST(ImageMetrics, OnlyMaskedPixelsCount) {
  const int w = 20, h = 20;
  const auto a = texturedImage(w, h, 4, 3);
  auto b = a;
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 0);
  for (int i = 0; i < w * h; ++i) {
    if (i % 2 == 0) {
      mask[static_cast<std::size_t>(i)] = 255;
      b[static_cast<std::size_t>(i) * 4] += 6;  // red only, in masked pixels
    } else {
      b[static_cast<std::size_t>(i) * 4 + 1] = 0;  // large errors outside the mask
    }
  }
  const ImageErrors e = compareImages(a, b, w, h, 4, mask);
  EXPECT_EQ(e.pixels, static_cast<std::size_t>(w * h / 2));
  EXPECT_DOUBLE_EQ(e.rmse, std::sqrt(36.0 / 3.0));  // one channel of three off by 6
  EXPECT_DOUBLE_EQ(e.max_abs_error, 6.0);
}

TEST(ImageMetrics, SsimFallsWithNoiseAndIsLowForUnrelatedImages) {
  const auto a = texturedImage(64, 64, 3, 4);
  auto slightly = a, very = a;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> small(-3, 3), large(-40, 40);
  for (std::size_t i = 0; i < a.size(); ++i) {
    slightly[i] = static_cast<std::uint8_t>(std::clamp(a[i] + small(rng), 0, 255));
    very[i] = static_cast<std::uint8_t>(std::clamp(a[i] + large(rng), 0, 255));
  }
  const double s_slight = compareImages(a, slightly, 64, 64, 3).ssim;
  const double s_very = compareImages(a, very, 64, 64, 3).ssim;
  const double s_other = compareImages(a, texturedImage(64, 64, 3, 99), 64, 64, 3).ssim;
  EXPECT_GT(s_slight, s_very);
  EXPECT_GT(s_slight, 0.9);
  EXPECT_LT(s_very, 0.8);
  EXPECT_LT(s_other, s_very);
}

TEST(ImageMetrics, MismatchedSizesAreRejected) {
  const auto a = texturedImage(10, 10, 4, 6);
  const auto b = texturedImage(10, 9, 4, 6);
  EXPECT_THROW(compareImages(a, b, 10, 10, 4), std::invalid_argument);
  EXPECT_THROW(compareImages(a, a, 10, 10, 4, std::vector<std::uint8_t>(5, 1)),
               std::invalid_argument);
  EXPECT_THROW(compareImages(a, a, 10, 10, 2), std::invalid_argument);
}

TEST(ImageMetrics, AnEmptyMaskSelectionComparesNothing) {
  const auto a = texturedImage(12, 12, 3, 7);
  const ImageErrors e = compareImages(a, a, 12, 12, 3, std::vector<std::uint8_t>(144, 0));
  EXPECT_EQ(e.pixels, 0u);
  EXPECT_TRUE(std::isnan(e.ssim));
}

}  // namespace
}  // namespace skin
