#include "reference/image_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skin {
namespace {

constexpr int kRadius = 5;  // 11x11 window
constexpr double kSigma = 1.5;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

std::vector<double> channelOf(const std::vector<std::uint8_t>& image, int channels, int channel) {
  std::vector<double> v(image.size() / static_cast<std::size_t>(channels));
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = image[i * static_cast<std::size_t>(channels) + static_cast<std::size_t>(channel)];
  }
  return v;
}

double psnrOfRmse(double rmse) {
  return rmse > 0.0 ? 20.0 * std::log10(255.0 / rmse) : std::numeric_limits<double>::infinity();
}

}  // namespace

std::vector<double> ssimMap(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                            int width, int height, int channels, int channel) {
  checkSizes(a, b, width, height, channels);
  if (channel < 0 || channel > 2) {
    throw std::invalid_argument("ssimMap: channel " + std::to_string(channel) +
                                " (must be 0, 1 or 2)");
  }
  const std::vector<double> ya = channelOf(a, channels, channel);
  const std::vector<double> yb = channelOf(b, channels, channel);
  double window[2 * kRadius + 1];
  double total = 0.0;
  for (int i = -kRadius; i <= kRadius; ++i) {
    window[i + kRadius] = std::exp(-(i * i) / (2.0 * kSigma * kSigma));
    total += window[i + kRadius];
  }
  for (double& w : window) w /= total;  // separable: the 2-D window is w[i]·w[j], summing to 1
  constexpr double kC1 = (0.01 * 255) * (0.01 * 255);
  constexpr double kC2 = (0.03 * 255) * (0.03 * 255);
  std::vector<double> map(ya.size(), kNaN);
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
  double sum2[3] = {0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    if (!mask.empty() && mask[i] == 0) continue;
    ++e.pixels;
    for (int c = 0; c < 3; ++c) {
      const std::size_t k = i * static_cast<std::size_t>(channels) + c;
      const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
      sum2[c] += d * d;
      e.max_abs_error = std::max(e.max_abs_error, std::abs(d));
    }
  }
  if (e.pixels == 0) {
    e.psnr_channel_db = {kNaN, kNaN, kNaN};
    e.ssim_channel = {kNaN, kNaN, kNaN};
    e.ssim = kNaN;
    return e;
  }
  e.rmse = std::sqrt((sum2[0] + sum2[1] + sum2[2]) / (3.0 * e.pixels));
  e.psnr_db = psnrOfRmse(e.rmse);
  for (int c = 0; c < 3; ++c) {
    e.psnr_channel_db[c] = psnrOfRmse(std::sqrt(sum2[c] / static_cast<double>(e.pixels)));
  }
  double ssim_total = 0.0;
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> map = ssimMap(a, b, width, height, channels, c);
    double ssim_sum = 0.0;
    std::size_t counted = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if ((!mask.empty() && mask[i] == 0) || std::isnan(map[i])) continue;
      ssim_sum += map[i];
      ++counted;
    }
    e.ssim_pixels = counted;  // the same pixels for every channel
    e.ssim_channel[c] = counted > 0 ? ssim_sum / static_cast<double>(counted) : kNaN;
    ssim_total += e.ssim_channel[c];
  }
  e.ssim = ssim_total / 3.0;
  return e;
}

ScatterErrors scatterErrors(const std::vector<float>& gpu, const std::vector<float>& gpu_plain,
                            const std::vector<float>& ref, const std::vector<float>& ref_noscatter,
                            int width, int height, const std::vector<std::uint8_t>& mask) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("scatterErrors: size " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  const std::size_t n = static_cast<std::size_t>(width) * height;
  const std::vector<float>* images[] = {&gpu, &gpu_plain, &ref, &ref_noscatter};
  const char* names[] = {"gpu", "gpu_plain", "ref", "ref_noscatter"};
  for (int i = 0; i < 4; ++i) {
    if (images[i]->size() != 3 * n) {
      throw std::invalid_argument("scatterErrors: " + std::string(names[i]) + " holds " +
                                  std::to_string(images[i]->size()) + " floats, " +
                                  std::to_string(width) + "x" + std::to_string(height) +
                                  " RGB needs " + std::to_string(3 * n));
    }
  }
  if (!mask.empty() && mask.size() != n) {
    throw std::invalid_argument("scatterErrors: mask holds " + std::to_string(mask.size()) +
                                " bytes for " + std::to_string(n) + " pixels");
  }
  ScatterErrors e;
  double num2[3] = {0.0, 0.0, 0.0};
  double den2[3] = {0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    if (!mask.empty() && mask[i] == 0) continue;
    bool finite = true;
    for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) {
      finite = finite && std::isfinite(gpu[k]) && std::isfinite(gpu_plain[k]) &&
               std::isfinite(ref[k]) && std::isfinite(ref_noscatter[k]);
    }
    if (!finite) {
      ++e.non_finite_pixels;
      continue;
    }
    ++e.pixels;
    for (int c = 0; c < 3; ++c) {
      const std::size_t k = 3 * i + static_cast<std::size_t>(c);
      const double added_gpu = static_cast<double>(gpu[k]) - gpu_plain[k];
      const double added_ref = static_cast<double>(ref[k]) - ref_noscatter[k];
      num2[c] += (added_gpu - added_ref) * (added_gpu - added_ref);
      den2[c] += added_ref * added_ref;
    }
  }
  for (int c = 0; c < 3; ++c) {
    e.error[c] = den2[c] > 0.0 ? std::sqrt(num2[c] / den2[c]) : kNaN;
    e.denominator_rms[c] = e.pixels > 0 ? std::sqrt(den2[c] / static_cast<double>(e.pixels)) : kNaN;
  }
  const double den_total = den2[0] + den2[1] + den2[2];
  e.mean = den_total > 0.0 ? std::sqrt((num2[0] + num2[1] + num2[2]) / den_total) : kNaN;
  return e;
}

}  // namespace skin
