// Where the Poisson blur needs highp: the shader's arithmetic (fp16_blur_model.hpp) run on the
// CPU with every intermediate rounded to fp16, as mediump runs on Mali and Adreno (llvmpipe
// computes mediump in fp32 and would hide all of this). Each test states one finding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fp16_blur_model.hpp"
#include "passes/blur_kernel.hpp"

namespace skin {
namespace {

using test::Arithmetic;
using test::BlurModelInputs;
using test::Precision;

constexpr Arithmetic kHighp{Precision::kHighp};
constexpr Arithmetic kMediump{Precision::kMediump};
constexpr Arithmetic kMediumpFtz{Precision::kMediumpFlushDenormals};
constexpr int kSize = 32;

// The blur of a constant, fully covered light map at its centre texel (ideally the constant).
glm::vec4 blurConstant(const Arithmetic& a, float value, const BlurPassKernel& kernel,
                       bool normalise = false, float stretch_encoded = 0.5f) {
  const std::vector<float> map = test::constantLightMap(kSize, value);
  BlurModelInputs in;
  in.light_map = &map;
  in.size = kSize;
  in.stretch_encoded = stretch_encoded;
  return test::modelBlurTexel(a, in, kernel, kSize / 2, kSize / 2, normalise).out;
}

float relativeError(float got, float want) {
  return std::abs(got - want) / std::abs(want);
}

glm::vec3 weightSum(const BlurPassKernel& kernel) {
  glm::vec3 total(0.0f);
  for (const auto& w : kernel.weights) total += w;
  return total;
}

TEST(Fp16Model, TheModelInHighpLeavesAConstantConstant) {
  for (float c : {1e-6f, 1.0f, 1e5f}) {
    const glm::vec4 out = blurConstant(kHighp, c, fitBlurKernels(1, 12)[0]);
    // The fp32 model reads the fp16-stored map; 1e5 is not storable (see below), so compare
    // with what the map holds.
    const float stored = glm::unpackHalf1x16(glm::packHalf1x16(c));
    if (!std::isfinite(stored)) continue;
    for (int ch = 0; ch < 3; ++ch) EXPECT_LT(relativeError(out[ch], stored), 1e-5f) << c;
  }
}

// Finding 1: fp16 storage itself ends at 65504. Irradiance 1e5 stored to an RGBA16F light
// map becomes +Inf whatever precision the shader computes in: the irradiance pass has to
// clamp (or scale, as the RGBA8 path does) before it stores.
TEST(Fp16Model, HalfFloatStorageOverflowsToInfinityAbove65504) {
  EXPECT_EQ(kMediump(65504.0f), 65504.0f);
  EXPECT_TRUE(std::isinf(kMediump(65520.0f)));  // rounds up past the largest half
  EXPECT_TRUE(std::isinf(kMediump(1e5f)));
}

// Finding 2: the accumulator. Un-normalised Gaussian weights (centre 1) would make
// sum += w * s reach sum(w) * irradiance before the final division and overflow a mediump
// accumulator far below fp16's own limit; fitBlurKernels therefore normalises each channel's
// weights to 1, after which the accumulator never exceeds the largest input and mediump holds
// up to 65504.
TEST(Fp16Model, NormalisedWeightsKeepAMediumpAccumulatorInRange) {
  const BlurPassKernel kernel = fitBlurKernels(1, 12)[0];
  const glm::vec3 total = weightSum(kernel);
  std::printf("[fp16] blur weight sums r %.3f g %.3f b %.3f\n", total.r, total.g, total.b);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(total[ch], 1.0f, 1e-5f) << ch;
  // Mediump survives up to the storable maximum.
  const glm::vec4 mediump = blurConstant(kMediump, 60000.0f, kernel);
  for (int ch = 0; ch < 3; ++ch) {
    ASSERT_TRUE(std::isfinite(mediump[ch]));
    EXPECT_LT(relativeError(mediump[ch], 60000.0f), 5e-3f) << ch;
  }
  // Scaled back up to centre-1 weights, the same irradiance overflows: the reason for it.
  BlurPassKernel raw = kernel;
  for (auto& w : raw.weights) w /= kernel.weights[0];
  const glm::vec3 raw_total = weightSum(raw);
  const float widest = std::max({raw_total.r, raw_total.g, raw_total.b});
  EXPECT_GT(widest, 2.0f);
  const glm::vec4 overflowed = blurConstant(kMediump, 1.2f * Arithmetic::kMaxHalf / widest, raw);
  EXPECT_TRUE(std::isinf(overflowed.r) || std::isnan(overflowed.r)) << overflowed.r;
}

// Finding 3: low light. Below 2^-14 = 6.1e-5 fp16 is subnormal: irradiance 1e-6 is held
// with ~6% steps, the weighted taps w * s fall onto the same coarse grid, and GPUs whose fp16
// units flush denormals return black. Measured error per decade of irradiance.
TEST(Fp16Model, LowIrradianceLosesPrecisionAndFlushesToBlack) {
  const BlurPassKernel kernel = fitBlurKernels(1, 12)[0];
  float error_at[8] = {};
  int i = 0;
  for (float c : {1e-7f, 1e-6f, 1e-5f, 1e-4f, 1e-3f, 1e-2f, 1e-1f, 1.0f}) {
    const float stored = glm::unpackHalf1x16(glm::packHalf1x16(c));
    float worst = 0.0f;
    const glm::vec4 out = blurConstant(kMediump, c, kernel);
    for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, relativeError(out[ch], stored));
    const glm::vec4 ftz = blurConstant(kMediumpFtz, c, kernel);
    std::printf("[fp16] irradiance %.0e: mediump blur error %.3f%%, with denormal flush %s\n", c,
                100.0f * worst, ftz.r == 0.0f ? "black" : "kept");
    error_at[i++] = worst;
  }
  EXPECT_GT(error_at[1], 0.01f) << "1e-6: more than 1% off in mediump";
  EXPECT_LT(error_at[4], 0.005f) << "1e-3: mediump is within 0.5%";
  EXPECT_LT(error_at[7], 0.005f);
  EXPECT_EQ(blurConstant(kMediumpFtz, 1e-6f, kernel).r, 0.0f);
  EXPECT_EQ(blurConstant(kMediumpFtz, 1e-5f, kernel).r, 0.0f);
  // highp blurs the same stored values exactly.
  const float stored = glm::unpackHalf1x16(glm::packHalf1x16(1e-6f));
  EXPECT_LT(relativeError(blurConstant(kHighp, 1e-6f, kernel).r, stored), 1e-5f);
}

// Finding 4: texture coordinates. uv = gl_FragCoord * texel_size in fp16 has 11 significant
// bits: exact texel centres up to 1024 texels; from 2048 on every centre is half a texel off
// and lands on a texel boundary, so bilinear filtering averages two texels (at 4096 pairs of
// neighbours even share one coordinate). The tap coordinates need highp above 1024 texels.
TEST(Fp16Model, TapCoordinatesNeedHighpAbove1024Texels) {
  for (int size : {256, 512, 1024, 2048, 4096}) {
    float worst = 0.0f;
    for (int x = 0; x < size; ++x) {
      const float exact = (x + 0.5f) / size;
      const float held = kMediump((x + 0.5f) * kMediump(1.0f / size));
      worst = std::max(worst, std::abs(held - exact) * size);
    }
    std::printf("[fp16] light map %d: mediump texel-centre error %.2f texels\n", size, worst);
    if (size <= 1024) {
      EXPECT_EQ(worst, 0.0f) << size;
    } else {
      EXPECT_GE(worst, 0.5f) << size;
    }
  }
  // What that does: multiplier 0 (the identity) on a 2048 checkerboard row averages
  // neighbours in mediump and is exact in highp.
  constexpr int kBig = 2048;
  std::vector<float> checker(static_cast<std::size_t>(kBig) * kBig * 4);
  for (int y = 0; y < kBig; ++y) {
    for (int x = 0; x < kBig; ++x) {
      float* t = &checker[(static_cast<std::size_t>(y) * kBig + x) * 4];
      t[0] = t[1] = t[2] = ((x + y) % 2) ? 1.0f : 0.0f;
      t[3] = 1.0f;
    }
  }
  BlurModelInputs in;
  in.light_map = &checker;
  in.size = kBig;
  in.kernel_encoded = 0.0f;
  const BlurPassKernel kernel = fitBlurKernels(1, 12)[0];
  int wrong_mediump = 0, wrong_highp = 0;
  for (int x = kBig - 64; x < kBig; ++x) {
    const float want = ((x + kBig - 1) % 2) ? 1.0f : 0.0f;
    wrong_mediump +=
        std::abs(test::modelBlurTexel(kMediump, in, kernel, x, kBig - 1).out.r - want) > 0.1f;
    wrong_highp +=
        std::abs(test::modelBlurTexel(kHighp, in, kernel, x, kBig - 1).out.r - want) > 0.1f;
  }
  EXPECT_EQ(wrong_highp, 0);
  EXPECT_GT(wrong_mediump, 32) << "of 64 texels near u = 1";
}

// Finding 5: the radius in texels, radius_mm * multiplier / mm_per_texel, is computed before
// it is scaled to uv. On a degenerate (zero-area in 3-D) triangle the stretch map holds its
// minimum, 2^-10 mm per texel; with --blur-scale 100 the product is ~6e5 texels, past fp16:
// uv_per_unit becomes +Inf and the taps NaN. At scale 1 it stays finite (~6000). Either highp
// for uv_per_unit or fold u_texel_size into the radius on the CPU (radius in uv units).
TEST(Fp16Model, RadiusInTexelsOverflowsMediumpAtLargeScaleOnTheSmallestStretch) {
  const BlurPassKernel wide = fitBlurKernels(1, 12, 100.0f)[0];
  const BlurPassKernel fitted = fitBlurKernels(1, 12)[0];
  BlurModelInputs in;
  const std::vector<float> map = test::constantLightMap(kSize, 0.5f);
  in.light_map = &map;
  in.size = kSize;
  in.stretch_encoded = 0.0f;  // 2^-10 mm per texel
  in.kernel_encoded = 1.0f;   // 255: 1.99x
  const auto wide_mediump = test::modelBlurTexel(kMediump, in, wide, 16, 16);
  const auto wide_highp = test::modelBlurTexel(kHighp, in, wide, 16, 16);
  const auto fitted_mediump = test::modelBlurTexel(kMediump, in, fitted, 16, 16);
  std::printf("[fp16] radius %.1f mm x 1.99 at 2^-10 mm/texel: uv per unit mediump %g, highp %g\n",
              wide.radius_mm, wide_mediump.uv_per_unit.x, wide_highp.uv_per_unit.x);
  EXPECT_TRUE(std::isinf(wide_mediump.uv_per_unit.x));
  EXPECT_FALSE(std::isfinite(wide_mediump.out.r));
  EXPECT_TRUE(std::isfinite(wide_highp.uv_per_unit.x));
  EXPECT_NEAR(wide_highp.out.r, 0.5f, 1e-4f);
  EXPECT_TRUE(std::isfinite(fitted_mediump.uv_per_unit.x));
  EXPECT_NEAR(fitted_mediump.out.r, 0.5f, 2e-3f);
}

// Not every quantity needs highp: the stretch decode exp2(s * 20 - 10) is within 0.75% of
// fp32 for every 8-bit value (the 8-bit encoding itself steps by 5.6%).
TEST(Fp16Model, StretchDecodeIsFineInMediump) {
  float worst = 0.0f;
  for (int b = 0; b < 256; ++b) {
    const float s = b / 255.0f;
    const float high = std::exp2(s * 20.0f - 10.0f);
    const float med = kMediump(std::exp2(kMediump(kMediump(kMediump(s) * 20.0f) - 10.0f)));
    worst = std::max(worst, relativeError(med, high));
  }
  std::printf("[fp16] stretch decode: worst mediump error %.3f%%\n", 100.0f * worst);
  EXPECT_LT(worst, 0.0075f);
}

// Nor the weights as uniforms: the outer weights of the narrow (blue) channel are tiny and
// some flush to zero in fp16, but they carry so little weight that the filter's variance
// moves by well under 1%.
TEST(Fp16Model, MediumpWeightsKeepTheFittedVariance) {
  for (int passes : {1, 4, 64}) {
    const BlurPassKernel k = fitBlurKernels(passes, 12)[0];
    std::vector<glm::vec3> half_weights;
    int flushed = 0;
    for (const auto& w : k.weights) {
      half_weights.push_back(kMediumpFtz(w));
      for (int ch = 0; ch < 3; ++ch) flushed += w[ch] > 0.0f && kMediumpFtz(w[ch]) == 0.0f;
    }
    const glm::dvec3 exact = discreteVariance(k.taps, k.weights, k.radius_mm);
    const glm::dvec3 half = discreteVariance(k.taps, half_weights, kMediump(k.radius_mm));
    std::printf("[fp16] %d passes: %d weights flush to zero in fp16\n", passes, flushed);
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_LT(std::abs(half[ch] - exact[ch]) / exact[ch], 0.01) << passes << " ch " << ch;
    }
  }
}

// Outside the blur, the same rounding shows one more place that needs highp: final.frag's
// Beckmann term exp((c2 - 1) / (c2 m^2)) / (pi m^2 c2^2) with c2 = (N.H)^2. Its guard lets
// N.H down to 1e-4; in fp16 c2^2 underflows to 0 below N.H ~ 0.017 (~0.11 where denormals
// flush), and the term is 0 / 0 = NaN. In fp32 it is a clean 0. Keep it highp (it is), or
// guard N.H > 0.15 before any mediump version.
TEST(Fp16Model, BeckmannSpecularIsNanInMediumpAtSmallNDotH) {
  auto beckmann = [](const Arithmetic& a, float n_dot_h, float m) {
    const float c2 = a(n_dot_h * n_dot_h);
    const float m2 = a(m * m);
    const float e = a(std::exp(a(a(c2 - 1.0f) / a(c2 * m2))));
    return a(e / a(a(3.14159265f * m2) * a(c2 * c2)));
  };
  float last_nan = 0.0f, last_nan_ftz = 0.0f;
  for (float n_dot_h = 1e-4f; n_dot_h <= 1.0f; n_dot_h += 1e-4f) {
    ASSERT_TRUE(std::isfinite(beckmann(kHighp, n_dot_h, 0.35f))) << n_dot_h;
    if (std::isnan(beckmann(kMediump, n_dot_h, 0.35f))) last_nan = n_dot_h;
    if (std::isnan(beckmann(kMediumpFtz, n_dot_h, 0.35f))) last_nan_ftz = n_dot_h;
  }
  std::printf(
      "[fp16] Beckmann (m = 0.35) is NaN in mediump for N.H up to %.4f (%.4f with "
      "denormals flushed)\n",
      last_nan, last_nan_ftz);
  EXPECT_GT(last_nan, 0.01f);
  EXPECT_GT(last_nan_ftz, 0.05f);
  EXPECT_LT(last_nan_ftz, 0.15f);
  EXPECT_NEAR(beckmann(kMediump, 0.95f, 0.35f), beckmann(kHighp, 0.95f, 0.35f),
              0.01f * beckmann(kHighp, 0.95f, 0.35f));
}

}  // namespace
}  // namespace skin
