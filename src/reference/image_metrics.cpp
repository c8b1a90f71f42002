#include "reference/image_metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skin {
namespace {

constexpr int kRadius = 5;  // 11x11 window
constexpr double kSigma = 1.5;

void checkSizes(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int width,
                int height, int channels) {
  if (width <= 0 || height <= 0 || (channels != 3 && channels != 4)) {
    throw std::invalid_argument("compareImages: size " + std::to_string(width) + "x" +
                                std::to_string(height) + "x" + std::to_string(channels) +
                                " (channels must be 3 or 4)");
  }
  const std::size_t expected = static_cast<std::size_t>(width) * height * channels;
  if (a.size() != expected || b.size() != expected) {
    throw std::invalid_argument("compareImages: images hold " + std::to_string(a.size()) + " and " +
                                std::to_string(b.size()) + " bytes, " + std::to_string(width) +
                                "x" + std::to_string(height) + "x" + std::to_string(channels) +
                                " needs " + std::to_string(expected));
  }
}

std::vector<double> luminance(const std::vector<std::uint8_t>& image, int channels) {
  std::vector<double> y(image.size() / static_cast<std::size_t>(channels));
  for (std::size_t i = 0; i < y.size(); ++i) {
    const std::uint8_t* p = &image[i * static_cast<std::size_t>(channels)];
    y[i] = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
  }
  return y;
}

}  // namespace

std::vector<double> ssimMap(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                            int width, int height, int channels) {
  checkSizes(a, b, width, height, channels);
  const std::vector<double> ya = luminance(a, channels);
  const std::vector<double> yb = luminance(b, channels);
  double window[2 * kRadius + 1];
  double total = 0.0;
  for (int i = -kRadius; i <= kRadius; ++i) {
    window[i + kRadius] = std::exp(-(i * i) / (2.0 * kSigma * kSigma));
    total += window[i + kRadius];
  }
  for (double& w : window) w /= total;  // separable: the 2-D window is w[i]·w[j], summing to 1
  constexpr double kC1 = (0.01 * 255) * (0.01 * 255);
  constexpr double kC2 = (0.03 * 255) * (0.03 * 255);
  std::vector<double> map(ya.size(), std::numeric_limits<double>::quiet_NaN());
  for (int y = kRadius; y < height - kRadius; ++y) {
    for (int x = kRadius; x < width - kRadius; ++x) {
      double mu_a = 0, mu_b = 0, aa = 0, bb = 0, ab = 0;
      for (int j = -kRadius; j <= kRadius; ++j) {
        for (int i = -kRadius; i <= kRadius; ++i) {
          const double w = window[i + kRadius] * window[j + kRadius];
          const std::size_t k = static_cast<std::size_t>(y + j) * width + (x + i);
          mu_a += w * ya[k];
          mu_b += w * yb[k];
          aa += w * ya[k] * ya[k];
          bb += w * yb[k] * yb[k];
          ab += w * ya[k] * yb[k];
        }
      }
      const double var_a = aa - mu_a * mu_a;
      const double var_b = bb - mu_b * mu_b;
      const double cov = ab - mu_a * mu_b;
      map[static_cast<std::size_t>(y) * width + x] =
          ((2 * mu_a * mu_b + kC1) * (2 * cov + kC2)) /
          ((mu_a * mu_a + mu_b * mu_b + kC1) * (var_a + var_b + kC2));
    }
  }
  return map;
}

ImageErrors compareImages(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                          int width, int height, int channels,
                          const std::vector<std::uint8_t>& mask) {
  checkSizes(a, b, width, height, channels);
  const std::size_t n = static_cast<std::size_t>(width) * height;
  if (!mask.empty() && mask.size() != n) {
    throw std::invalid_argument("compareImages: mask holds " + std::to_string(mask.size()) +
                                " bytes for " + std::to_string(n) + " pixels");
  }
  ImageErrors e;
  double sum2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!mask.empty() && mask[i] == 0) continue;
    ++e.pixels;
    for (int c = 0; c < 3; ++c) {
      const std::size_t k = i * static_cast<std::size_t>(channels) + c;
      const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
      sum2 += d * d;
      e.max_abs_error = std::max(e.max_abs_error, std::abs(d));
    }
  }
  if (e.pixels == 0) {
    e.ssim = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  e.rmse = std::sqrt(sum2 / (3.0 * e.pixels));
  e.psnr_db =
      e.rmse > 0.0 ? 20.0 * std::log10(255.0 / e.rmse) : std::numeric_limits<double>::infinity();
  const std::vector<double> map = ssimMap(a, b, width, height, channels);
  double ssim_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if ((!mask.empty() && mask[i] == 0) || std::isnan(map[i])) continue;
    ssim_sum += map[i];
    ++e.ssim_pixels;
  }
  e.ssim = e.ssim_pixels > 0 ? ssim_sum / e.ssim_pixels : std::numeric_limits<double>::quiet_NaN();
  return e;
}

}  // namespace skin
