// The reference converges: halving the surface sample spacing changes it by little, so what
// it reports is the profile's answer, not its own sampling.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "reference/reference_renderer.hpp"
#include "scene/default_head.hpp"

namespace skin {
namespace {

struct ChannelDifference {
  glm::dvec3 relative_l2{0.0};  // ‖a − b‖₂ / ‖b‖₂ over the head's pixels, per channel
  glm::dvec3 psnr_db{0.0};      // of the 8-bit sRGB images over the same pixels, per channel
  std::size_t pixels = 0;
};

// `a` against `b` (the finer one) over the pixels both masks call skin.
ChannelDifference difference(const ReferenceImage& a, const ReferenceImage& b) {
  glm::dvec3 num(0.0), den(0.0), squared_levels(0.0);
  ChannelDifference d;
  for (std::size_t i = 0; i < b.mask.size(); ++i) {
    if (!a.mask[i] || !b.mask[i]) continue;
    ++d.pixels;
    for (int c = 0; c < 3; ++c) {
      const double e = static_cast<double>(a.linear_rgb[3 * i + c]) - b.linear_rgb[3 * i + c];
      num[c] += e * e;
      den[c] += static_cast<double>(b.linear_rgb[3 * i + c]) * b.linear_rgb[3 * i + c];
      const double levels = static_cast<double>(a.srgb_rgba[4 * i + c]) - b.srgb_rgba[4 * i + c];
      squared_levels[c] += levels * levels;
    }
  }
  for (int c = 0; c < 3; ++c) {
    d.relative_l2[c] = den[c] > 0.0 ? std::sqrt(num[c] / den[c]) : 0.0;
    const double mse = d.pixels ? squared_levels[c] / d.pixels : 0.0;
    d.psnr_db[c] = mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : INFINITY;
  }
  return d;
}

TEST(ReferenceConvergence, HalvingTheSpacingOnASmallDefaultHeadChangesLittle) {
  // The default head at a coarse grid and small textures, 160x96, diffuse only (the specular
  // does not depend on the spacing): 0.4 mm against 0.2 mm samples (near the default 0.3 mm;
  // 0.3 against 0.15 takes twice as long). Measured relative L2 per channel (r, g, b):
  // 0.00169, 0.00336, 0.00291; asserted at twice that. Green and blue move more than red:
  // their gathered Gaussians (σ 0.22 and 0.43 mm) are the ones the spacing barely resolves.
  // The series 0.8, 0.6, 0.4, 0.3 mm against half: r 0.0048, 0.0041, 0.0017, 0.0011 and
  // g 0.0095, 0.0084, 0.0034, 0.0022.
  DefaultHeadOptions head;
  head.grid = 24;
  head.albedo_size = 128;
  head.kernel_map_size = 64;
  const Scene scene = makeDefaultHeadScene(head);
  ReferenceOptions options;
  options.width = 160;
  options.height = 96;
  options.use_cache = false;
  options.diffuse_only = true;
  options.sample_spacing_mm = 0.4;
  const ReferenceImage coarse = renderReference(scene, options);
  options.sample_spacing_mm = 0.2;
  const ReferenceImage fine = renderReference(scene, options);
  const ChannelDifference d = difference(coarse, fine);
  std::printf(
      "0.4 vs 0.2 mm over %zu head pixels: relative L2 r %.5f g %.5f b %.5f (%.1f s + %.1f s)\n",
      d.pixels, d.relative_l2.r, d.relative_l2.g, d.relative_l2.b, coarse.compute_seconds,
      fine.compute_seconds);
  EXPECT_GT(d.pixels, 2500u);
  EXPECT_LT(d.relative_l2.r, 2 * 0.00169);
  EXPECT_LT(d.relative_l2.g, 2 * 0.00336);
  EXPECT_LT(d.relative_l2.b, 2 * 0.00291);
}

// Measured (2 threads on a shared 2-core machine, 5 min in all): 71552 head pixels, relative L2
// r 0.00112 g 0.00217 b 0.00181 (diffuse only: 0.00112, 0.00217, 0.00182), 8-bit PSNR r 63.5
// g 60.0 b 61.8 dB; 2.06 M / 7.48 M samples, 30 s / 153 s.
// The figure the README quotes, by hand (minutes, not for CI): test_reference_convergence
// --gtest_also_run_disabled_tests --gtest_filter='*DefaultHeadAt800x480*'
TEST(ReferenceConvergence, DISABLED_DefaultHeadAt800x480HalvingThe0_3mmSpacing) {
  const Scene scene = makeDefaultHeadScene();
  ReferenceOptions options;
  options.use_cache = false;
  for (const bool diffuse_only : {false, true}) {
    options.diffuse_only = diffuse_only;
    options.sample_spacing_mm = 0.3;
    const ReferenceImage coarse = renderReference(scene, options);
    options.sample_spacing_mm = 0.15;
    const ReferenceImage fine = renderReference(scene, options);
    const ChannelDifference d = difference(coarse, fine);
    std::printf(
        "%s, 0.3 vs 0.15 mm, 800x480, %zu head pixels: relative L2 r %.5f g %.5f b %.5f; "
        "8-bit PSNR r %.2f g %.2f b %.2f dB; %zu / %zu samples in %.1f s / %.1f s\n",
        diffuse_only ? "diffuse only" : "full image", d.pixels, d.relative_l2.r, d.relative_l2.g,
        d.relative_l2.b, d.psnr_db.r, d.psnr_db.g, d.psnr_db.b, coarse.surface_samples,
        fine.surface_samples, coarse.compute_seconds, fine.compute_seconds);
  }
}

}  // namespace
}  // namespace skin
