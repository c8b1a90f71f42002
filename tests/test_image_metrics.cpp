// Image error metrics over a mask: values a reader can work out by hand. SSIM is per channel,
// and the scattering error compares the light a technique adds with the light the physics adds.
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
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(e.psnr_channel_db[c], std::numeric_limits<double>::infinity());
    EXPECT_DOUBLE_EQ(e.ssim_channel[c], 1.0);
  }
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
  // Per channel: red is off by 6 everywhere it counts, green and blue not at all.
  EXPECT_NEAR(e.psnr_channel_db[0], 20.0 * std::log10(255.0 / 6.0), 1e-12);
  EXPECT_EQ(e.psnr_channel_db[1], std::numeric_limits<double>::infinity());
  EXPECT_EQ(e.psnr_channel_db[2], std::numeric_limits<double>::infinity());
}

// A change in red alone: luminance SSIM weighs red 0.21 and would barely move; the red
// channel's SSIM falls as far as any channel's would, green's and blue's stay exactly 1, and the
// scalar is their mean.
TEST(ImageMetrics, SsimIsPerChannelAndSeesARedOnlyChange) {
  const auto a = texturedImage(64, 64, 3, 8);
  auto red = a, green = a;
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> noise(-25, 25);
  for (std::size_t i = 0; i < a.size(); i += 3) {
    const int n = noise(rng);
    red[i] = static_cast<std::uint8_t>(std::clamp(a[i] + n, 0, 255));
    green[i + 1] = static_cast<std::uint8_t>(std::clamp(a[i + 1] + n, 0, 255));
  }
  const ImageErrors r = compareImages(a, red, 64, 64, 3);
  const ImageErrors g = compareImages(a, green, 64, 64, 3);
  EXPECT_LT(r.ssim_channel[0], 0.9);
  EXPECT_DOUBLE_EQ(r.ssim_channel[1], 1.0);
  EXPECT_DOUBLE_EQ(r.ssim_channel[2], 1.0);
  EXPECT_NEAR(r.ssim, (r.ssim_channel[0] + 2.0) / 3.0, 1e-12);
  // The same noise in green instead: the same drop, now in green's SSIM.
  EXPECT_DOUBLE_EQ(g.ssim_channel[0], 1.0);
  EXPECT_NEAR(g.ssim_channel[1], r.ssim_channel[0], 0.05);
  EXPECT_LT(r.psnr_channel_db[0], r.psnr_db);  // the whole-picture PSNR dilutes red by 3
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
  EXPECT_TRUE(std::isnan(e.ssim_channel[0]));
  EXPECT_TRUE(std::isnan(e.psnr_channel_db[2]));
}

// --- The scattering error -----------------------------------------------------------------

// Synthetic linear images of w x h: ref_noscatter a smooth field, ref = ref_noscatter plus a
// per-channel "scattering" term; gpu_plain shares a different unscattered part (the GPU's own
// shadows, say), which must cancel.
struct ScatterScene {
  int w = 24, h = 16;
  std::vector<float> ref, ref_noscatter, gpu_plain;
  std::vector<float> added;  // ref − ref_noscatter
  ScatterScene() {
    const std::size_t n = static_cast<std::size_t>(w) * h * 3;
    ref.resize(n);
    ref_noscatter.resize(n);
    gpu_plain.resize(n);
    added.resize(n);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int c = 0; c < 3; ++c) {
          const std::size_t k = (static_cast<std::size_t>(y) * w + x) * 3 + c;
          ref_noscatter[k] = 0.2f + 0.01f * x + 0.02f * y * (c + 1);
          gpu_plain[k] = ref_noscatter[k] * 0.9f + 0.05f;  // differs, and cancels
          added[k] = (c == 0 ? 0.1f : 0.02f) * std::sin(0.5f * x + 0.3f * y + c);
          ref[k] = ref_noscatter[k] + added[k];
        }
      }
    }
  }
  // The GPU adding `fraction[c]` of the physics' scattering on top of its own plain image.
  std::vector<float> gpu(const std::array<float, 3>& fraction) const {
    std::vector<float> g(gpu_plain.size());
    for (std::size_t k = 0; k < g.size(); ++k) g[k] = gpu_plain[k] + fraction[k % 3] * added[k];
    return g;
  }
};

TEST(ScatterErrors, ExactIsZeroNoneIsOneHalfIsAHalf) {
  const ScatterScene s;
  const ScatterErrors exact =
      scatterErrors(s.gpu({1, 1, 1}), s.gpu_plain, s.ref, s.ref_noscatter, s.w, s.h);
  const ScatterErrors none =
      scatterErrors(s.gpu_plain, s.gpu_plain, s.ref, s.ref_noscatter, s.w, s.h);
  const ScatterErrors mixed =
      scatterErrors(s.gpu({0.5f, 1.f, 0.f}), s.gpu_plain, s.ref, s.ref_noscatter, s.w, s.h);
  EXPECT_EQ(exact.pixels, static_cast<std::size_t>(s.w * s.h));
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(exact.error[c], 0.0, 1e-5) << c;
    EXPECT_NEAR(none.error[c], 1.0, 1e-12) << c;
  }
  EXPECT_NEAR(exact.mean, 0.0, 1e-5);
  EXPECT_NEAR(none.mean, 1.0, 1e-12);
  EXPECT_NEAR(mixed.error[0], 0.5, 1e-5);
  EXPECT_NEAR(mixed.error[1], 0.0, 1e-5);
  EXPECT_NEAR(mixed.error[2], 1.0, 1e-5);
  // The denominator is the RMS of ref − ref_noscatter, whatever the GPU did.
  for (int c = 0; c < 3; ++c) {
    double sum2 = 0.0;
    for (std::size_t k = c; k < s.added.size(); k += 3) sum2 += double(s.added[k]) * s.added[k];
    // (to float rounding: the function takes ref − ref_noscatter, not `added` itself)
    EXPECT_NEAR(mixed.denominator_rms[c], std::sqrt(sum2 / (s.w * s.h)),
                1e-6 * mixed.denominator_rms[c])
        << c;
    EXPECT_DOUBLE_EQ(mixed.denominator_rms[c], none.denominator_rms[c]);
  }
  // The mean is √Σnum² / √Σden²: red's half counts with red's larger denominator.
  const double d0 = mixed.denominator_rms[0], d1 = mixed.denominator_rms[1],
               d2 = mixed.denominator_rms[2];
  EXPECT_NEAR(mixed.mean, std::sqrt((0.25 * d0 * d0 + d2 * d2) / (d0 * d0 + d1 * d1 + d2 * d2)),
              1e-5);
}

TEST(ScatterErrors, AChannelWithoutScatteringIsNaN) {
  ScatterScene s;
  for (std::size_t k = 2; k < s.ref.size(); k += 3) s.ref[k] = s.ref_noscatter[k];  // no blue
  const ScatterErrors e =
      scatterErrors(s.gpu({1, 1, 1}), s.gpu_plain, s.ref, s.ref_noscatter, s.w, s.h);
  EXPECT_TRUE(std::isnan(e.error[2]));
  EXPECT_EQ(e.denominator_rms[2], 0.0);
  EXPECT_NEAR(e.error[0], 0.0, 1e-5);
  EXPECT_TRUE(std::isfinite(e.mean));
}

TEST(ScatterErrors, OnlyMaskedFinitePixelsCount) {
  ScatterScene s;
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(s.w) * s.h, 1);
  std::vector<float> gpu = s.gpu({1, 1, 1});
  // Unmasked pixels may be anything; a masked NaN or Inf is skipped and counted.
  for (std::size_t i = 0; i < mask.size(); i += 5) {
    mask[i] = 0;
    gpu[3 * i] = 1e6f;
  }
  gpu[3 * 1 + 1] = std::numeric_limits<float>::quiet_NaN();
  s.ref[3 * 2] = std::numeric_limits<float>::infinity();
  const ScatterErrors e = scatterErrors(gpu, s.gpu_plain, s.ref, s.ref_noscatter, s.w, s.h, mask);
  const std::size_t masked = mask.size() - (mask.size() + 4) / 5;
  EXPECT_EQ(e.non_finite_pixels, 2u);
  EXPECT_EQ(e.pixels, masked - 2);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.error[c], 0.0, 1e-5) << c;
  EXPECT_THROW(scatterErrors(gpu, s.gpu_plain, s.ref, {1.f}, s.w, s.h), std::invalid_argument);
  EXPECT_THROW(scatterErrors(gpu, s.gpu_plain, s.ref, s.ref_noscatter, s.w, s.h, {1, 0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace skin
