// Paper step 3: the Poisson-disc blur pass, property by property.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gl_test_env.hpp"
#include "passes/poisson_blur_pass.hpp"
#include "passes/stretch_map_pass.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kSize = 64;
// The stretch map stores log2(mm per texel); byte 128 decodes to 2^(128/255*20-10) mm.
constexpr std::uint8_t kStretchByte = 128;

class PoissonBlurTest : public test::GlTest {
 protected:
  void SetUp() override {
    test::GlTest::SetUp();
    if (IsSkipped()) return;
    pass_ = std::make_unique<PoissonBlurPass>(true);
    for (auto& t : targets_) {
      t = RenderTarget(kSize, kSize, formats::kRgba16f, DepthAttachment::kNone, "blur test");
    }
    setCoverage([](int, int) { return true; });
  }
  // Chart coverage as the stretch map sees it (a = 1 where a chart covers the texel).
  void setCoverage(const std::function<bool(int, int)>& covered) {
    std::vector<std::uint8_t> stretch(kSize * kSize * 4);
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        std::uint8_t* s = &stretch[(y * kSize + x) * 4];
        s[0] = s[1] = kStretchByte;
        s[2] = 0;
        s[3] = covered(x, y) ? 255 : 0;
      }
    }
    stretch_ = Texture2D(kSize, kSize, formats::kRgba8, stretch.data(),
                         {GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE}, "test stretch");
  }
  void setKernelMap(std::uint8_t value) {
    std::vector<std::uint8_t> k(kSize * kSize, value);
    kernel_map_ = Texture2D(kSize, kSize, formats::kR8, k.data(),
                            {GL_LINEAR, GL_LINEAR, GL_CLAMP_TO_EDGE}, "test kernel size");
  }
  static float mmPerTexel() { return decodeMmPerTexel(kStretchByte / 255.0f); }
  // One pass with the disc radius set to `radius_texels` at multiplier 1.
  static BlurPassKernel kernelWithRadius(float radius_texels, int pass = 0) {
    BlurPassKernel k = fitBlurKernels(pass + 1, 12)[static_cast<std::size_t>(pass)];
    k.radius_mm = radius_texels * mmPerTexel();
    return k;
  }
  BlurInputs blurInputs() const {
    BlurInputs inputs;
    inputs.stretch_map = &stretch_;
    inputs.kernel_size_map = kernel_map_ ? &kernel_map_ : nullptr;
    return inputs;
  }
  std::vector<float> blur(const std::vector<float>& source,
                          const std::vector<BlurPassKernel>& kernels, int dilate_first) {
    targets_[0].uploadRgbaFloat(source);
    const BlurInputs inputs = blurInputs();
    int current = 0;
    for (std::size_t i = 0; i < kernels.size(); ++i) {
      pass_->run(targets_[current], targets_[1 - current], kernels[i], inputs,
                 i == 0 ? dilate_first : 0);
      current = 1 - current;
    }
    return targets_[current].readRgbaFloat();
  }
  // The renderer's path: every pass also writes the running weighted sum of stages.
  std::vector<float> blurSummed(const std::vector<float>& source,
                                const std::vector<BlurPassKernel>& kernels) {
    RenderTarget sums[2] = {
        RenderTarget(kSize, kSize, formats::kRgba16f, DepthAttachment::kNone, "test sum 0"),
        RenderTarget(kSize, kSize, formats::kRgba16f, DepthAttachment::kNone, "test sum 1")};
    const MrtFramebuffer outputs[2] = {
        MrtFramebuffer(targets_[0].texture(), sums[0].texture(), 0, "test output 0"),
        MrtFramebuffer(targets_[1].texture(), sums[1].texture(), 0, "test output 1")};
    targets_[0].uploadRgbaFloat(source);
    const BlurInputs inputs = blurInputs();
    int current = 0;
    for (std::size_t i = 0; i < kernels.size(); ++i) {
      pass_->runSummed(targets_[current], i == 0 ? nullptr : &sums[current].texture(),
                       outputs[1 - current], kernels[i], inputs, 0);
      current = 1 - current;
    }
    return sums[current].readRgbaFloat();
  }
  static std::vector<float> constant(glm::vec3 c, const std::function<bool(int, int)>& covered) {
    std::vector<float> v(kSize * kSize * 4, 0.0f);
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        if (!covered(x, y)) continue;
        float* t = &v[(y * kSize + x) * 4];
        t[0] = c.r, t[1] = c.g, t[2] = c.b, t[3] = 1.0f;
      }
    }
    return v;
  }
  static std::vector<float> impulse(int cx, int cy) {
    auto v = constant(glm::vec3(0.0f), [](int, int) { return true; });
    float* t = &v[(cy * kSize + cx) * 4];
    t[0] = t[1] = t[2] = 1.0f;
    return v;
  }
  // Farthest texel from (cx, cy) whose red channel exceeds `threshold`.
  static float extent(const std::vector<float>& v, int cx, int cy, float threshold = 1e-4f) {
    float farthest = 0.0f;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        if (test::texel(v, kSize, x, y)[0] > threshold) {
          farthest = std::max(farthest, std::hypot(float(x - cx), float(y - cy)));
        }
      }
    }
    return farthest;
  }

  std::unique_ptr<PoissonBlurPass> pass_;
  RenderTarget targets_[2];
  Texture2D stretch_;
  Texture2D kernel_map_;
};

TEST_F(PoissonBlurTest, WeightsSumToOneSoAConstantStaysConstantOverEightPasses) {
  const glm::vec3 c(0.8f, 0.5f, 0.3f);
  std::vector<BlurPassKernel> kernels;
  for (int i = 0; i < 8; ++i) kernels.push_back(kernelWithRadius(5.0f, i));
  const auto out = blur(constant(c, [](int, int) { return true; }), kernels, 0);
  for (int i = 0; i < kSize * kSize; ++i) {
    for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(out[i * 4 + ch], c[ch], 1e-3f) << i;
  }
}

TEST_F(PoissonBlurTest, EnergyOfAnImpulseIsConserved) {
  const auto out = blur(impulse(32, 32), {kernelWithRadius(6.0f)}, 0);
  glm::dvec3 sum(0.0);
  for (int i = 0; i < kSize * kSize; ++i)
    sum += glm::dvec3(out[i * 4], out[i * 4 + 1], out[i * 4 + 2]);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(sum[ch], 1.0, 5e-3) << ch;
}

TEST_F(PoissonBlurTest, ImpulseSpreadsToTheDiscRadius) {
  for (float radius : {3.0f, 6.0f, 10.0f}) {
    const auto out = blur(impulse(32, 32), {kernelWithRadius(radius)}, 0);
    // The farthest tap lies on the rim; bilinear filtering adds up to one texel.
    const float e = extent(out, 32, 32);
    EXPECT_GE(e, radius - 1.0f) << radius;
    EXPECT_LE(e, radius + 1.5f) << radius;
  }
}

TEST_F(PoissonBlurTest, RadiusScalesWithTheKernelSizeMap) {
  setKernelMap(128);  // 1x
  const float base = extent(blur(impulse(32, 32), {kernelWithRadius(5.0f)}, 0), 32, 32);
  setKernelMap(255);  // 255/128 = 1.99x
  const float wide = extent(blur(impulse(32, 32), {kernelWithRadius(5.0f)}, 0), 32, 32);
  EXPECT_NEAR(wide, base * 255.0f / 128.0f, 1.5f);
  EXPECT_GT(wide, base + 3.0f);
}

TEST_F(PoissonBlurTest, MultiplierZeroIsTheIdentity) {
  setKernelMap(0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 2.0f);
  std::vector<float> source(kSize * kSize * 4);
  for (std::size_t i = 0; i < source.size(); ++i) source[i] = (i % 4 == 3) ? 1.0f : u(rng);
  targets_[0].uploadRgbaFloat(source);
  const auto stored = targets_[0].readRgbaFloat();  // the source as half floats
  const auto out = blur(source, {kernelWithRadius(8.0f)}, 0);
  for (std::size_t i = 0; i < out.size(); ++i) ASSERT_NEAR(out[i], stored[i], 1e-6f) << i;
}

TEST_F(PoissonBlurTest, DilationFillsExactlyTheBorderTexelsWithInteriorValues) {
  auto chart = [](int x, int y) { return x >= 20 && x < 44 && y >= 20 && y < 44; };
  setCoverage(chart);
  const glm::vec3 c(0.6f, 0.4f, 0.2f);
  constexpr int kDilate = 4;
  const auto out = blur(constant(c, chart), {kernelWithRadius(4.0f)}, kDilate);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const int dx = std::max({20 - x, x - 43, 0});
      const int dy = std::max({20 - y, y - 43, 0});
      const int chebyshev = std::max(dx, dy);
      const float* t = test::texel(out, kSize, x, y);
      if (chebyshev <= kDilate) {
        ASSERT_EQ(t[3], 1.0f) << x << "," << y << " at distance " << chebyshev;
        for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(t[ch], c[ch], 1e-3f) << x << "," << y;
      } else {
        ASSERT_EQ(t[3], 0.0f) << x << "," << y << " beyond the dilation was touched";
        ASSERT_EQ(t[0], 0.0f);
      }
    }
  }
}

TEST_F(PoissonBlurTest, GuttersNeverPullBlackIntoAChart) {
  // Taps of a wide kernel land far outside the chart; coverage weighting ignores them.
  auto chart = [](int x, int y) { return x >= 24 && x < 40 && y >= 24 && y < 40; };
  setCoverage(chart);
  const glm::vec3 c(1.0f, 0.7f, 0.5f);
  std::vector<BlurPassKernel> kernels;
  for (int i = 0; i < 8; ++i) kernels.push_back(kernelWithRadius(12.0f, i));
  const auto out = blur(constant(c, chart), kernels, 3);
  for (int y = 24; y < 40; ++y) {
    for (int x = 24; x < 40; ++x) {
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(test::texel(out, kSize, x, y)[ch], c[ch], 1e-3f);
    }
  }
}

// The fitted passes at a scale where the widest spans `widest_texels` of this light map.
std::vector<BlurPassKernel> fittedAtScale(int passes, float widest_texels) {
  const auto unit = fitBlurKernels(passes, 12);
  float widest = 0.0f;
  for (const auto& k : unit) widest = std::max(widest, k.radius_mm);
  const float mm_per_texel = decodeMmPerTexel(kStretchByte / 255.0f);
  return fitBlurKernels(passes, 12, widest_texels * mm_per_texel / widest);
}

TEST_F(PoissonBlurTest, SummedStagesEqualTheWeightedSumOfEachStage) {
  // The MRT path against the same stages read back one by one and summed on the CPU.
  const auto kernels = fittedAtScale(3, 8.0f);
  auto source = impulse(32, 32);
  for (int y = 20; y < 44; ++y) {
    for (int x = 36; x < 40; ++x) {  // and a bar, so stages differ over a larger area
      float* t = &source[(y * kSize + x) * 4];
      t[0] = 0.9f, t[1] = 0.6f, t[2] = 0.3f;
    }
  }
  std::vector<float> expected(source.size(), 0.0f);
  std::vector<float> stage = source;
  auto accumulate = [&](const std::vector<float>& s, const glm::vec3& w) {
    for (std::size_t i = 0; i < s.size(); i += 4) {
      for (int c = 0; c < 3; ++c) expected[i + c] += w[c] * s[i + c];
    }
  };
  accumulate(stage, kernels[0].source_weight);
  for (std::size_t i = 0; i < kernels.size(); ++i) {
    stage = blur(stage, {kernels[i]}, 0);
    accumulate(stage, kernels[i].stage_weight);
  }
  const auto summed = blurSummed(source, kernels);
  float worst = 0.0f;
  for (std::size_t i = 0; i < summed.size(); ++i) {
    if (i % 4 == 3) continue;
    worst = std::max(worst, std::abs(summed[i] - expected[i]));
  }
  EXPECT_LT(worst, 2e-3f);
}

TEST_F(PoissonBlurTest, SummedStagesKeepAConstantConstant) {
  // The stage weights sum to 1 per channel: a constant light map stays that constant.
  const glm::vec3 c(0.8f, 0.5f, 0.3f);
  const auto out = blurSummed(constant(c, [](int, int) { return true; }), fittedAtScale(4, 6.0f));
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(test::texel(out, kSize, x, y)[ch], c[ch], 1e-3f);
    }
  }
}

TEST_F(PoissonBlurTest, RedSpreadsFartherThanBlue) {
  // The stage weights follow the skin profile: red scatters widest, blue stays sharpest.
  const auto out = blurSummed(impulse(32, 32), fittedAtScale(3, 8.0f));
  const float* centre = test::texel(out, kSize, 32, 32);
  EXPECT_LT(centre[0], centre[1]);
  EXPECT_LT(centre[1], centre[2]);
  // Four texels out, red carries more than blue.
  const float* ring = test::texel(out, kSize, 36, 32);
  EXPECT_GT(ring[0], ring[2]);
}

}  // namespace
}  // namespace skin
