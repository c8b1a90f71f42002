// Issue 14: blur stages at the level their width needs. The fit counts what the levels add
// (downsampling, the taps' and the read-back's bilinear reconstruction); a stage run at a
// coarse level matches the same stage at full resolution on the slab's shadow edge; and a
// pass into a viewport of a larger allocation never reads what lies outside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "gl_test_env.hpp"
#include "passes/blur_kernel.hpp"
#include "passes/cull_pass.hpp"
#include "passes/downsample_pass.hpp"
#include "passes/mesh_upload.hpp"
#include "passes/poisson_blur_pass.hpp"
#include "passes/stretch_map_pass.hpp"
#include "scene/slab_scene.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

// --- The fit and the row model (CPU) --------------------------------------------------------

TEST(BlurLevelsFit, ZeroSpacingsGiveTheFixedPipelinesFitExactly) {
  for (int passes : {1, 3, 4}) {
    const auto fixed = fitBlurKernels(passes, 12, 1.3f);
    const auto zero = fitBlurKernels(passes, 12, 1.3f, std::vector<double>(passes + 1, 0.0));
    const auto empty = fitBlurKernels(passes, 12, 1.3f, {});
    ASSERT_EQ(zero.size(), fixed.size());
    for (std::size_t k = 0; k < fixed.size(); ++k) {
      EXPECT_EQ(zero[k].radius_mm, fixed[k].radius_mm);
      EXPECT_EQ(empty[k].radius_mm, fixed[k].radius_mm);
      EXPECT_EQ(zero[k].variance_mm2, fixed[k].variance_mm2);
      for (std::size_t t = 0; t < fixed[k].weights.size(); ++t)
        EXPECT_EQ(zero[k].weights[t], fixed[k].weights[t]);
    }
    EXPECT_EQ(profileFitResidual(fixed, {}), profileFitResidual(fixed));
  }
}

TEST(BlurLevelsFit, BilinearReconstructionAddsASixthOfTheSpacingSquared) {
  // Brute force: the two-texel read at fraction f has second moment f (1 - f) h^2 about the
  // point; its mean over f is h^2 / 6.
  const double h = 0.37;
  double sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double f = (i + 0.5) / n;
    sum += (1.0 - f) * (f * h) * (f * h) + f * ((1.0 - f) * h) * ((1.0 - f) * h);
  }
  EXPECT_NEAR(bilinearReconstructionVariance(h), sum / n, 1e-9);
  EXPECT_EQ(bilinearReconstructionVariance(0.0), 0.0);
}

TEST(BlurLevelsFit, DownsamplingAddsTheVarianceOfItsChainOfBoxes) {
  // Three 2x steps from 0.1 mm: the filter is the convolution of three two-tap means at
  // spacings 0.1, 0.2, 0.4 mm, each of variance (h / 2)^2.
  std::vector<double> filter{1.0};
  double h = 0.1;
  for (int step = 0; step < 3; ++step, h *= 2.0) {
    // Taps at -h/2 and +h/2 in units of 0.05 mm: offsets of h / 0.05 samples apart.
    const int apart = static_cast<int>(std::lround(h / 0.05));
    std::vector<double> next(filter.size() + apart, 0.0);
    for (std::size_t i = 0; i < filter.size(); ++i) {
      next[i] += 0.5 * filter[i];
      next[i + apart] += 0.5 * filter[i];
    }
    filter.swap(next);
  }
  double mean = 0.0, second = 0.0;
  for (std::size_t i = 0; i < filter.size(); ++i) mean += filter[i] * i * 0.05;
  for (std::size_t i = 0; i < filter.size(); ++i) {
    second += filter[i] * (i * 0.05 - mean) * (i * 0.05 - mean);
  }
  EXPECT_NEAR(downsampleVariance(0.1, 0.8), second, 1e-12);
  EXPECT_EQ(downsampleVariance(0.4, 0.4), 0.0);
}

// Levels the rule gives: pass k at the coarsest level where its stage's cumulative
// sigma still spans a texel, never finer than the pass before.
std::vector<int> levelsBySigma(const std::vector<BlurPassKernel>& kernels, double base_mm,
                               int coarsest) {
  std::vector<int> levels;
  double variance = 0.0;
  int level = 0;
  for (const auto& k : kernels) {
    variance += (k.variance_mm2.x + k.variance_mm2.y + k.variance_mm2.z) / 3.0;
    while (level < coarsest && base_mm * (1 << (level + 1)) <= std::sqrt(variance)) ++level;
    levels.push_back(level);
  }
  return levels;
}

std::vector<double> spacingsFor(const std::vector<int>& levels, double base_mm) {
  std::vector<double> spacing{base_mm};
  for (int l : levels) spacing.push_back(base_mm * (1 << l));
  return spacing;
}

TEST(BlurLevelsFit, TheFitAtLevelsKeepsTheProfilesResidualWhereTheFixedFitWouldDrift) {
  // 0.25 mm texels: the 3-pass stages run at levels 0, 1, 2.
  const double base_mm = 0.25;
  const auto fixed = fitBlurKernels(3, 12);
  const std::vector<int> levels = levelsBySigma(fixed, base_mm, 4);
  ASSERT_EQ(levels, (std::vector<int>{0, 1, 2}));
  const std::vector<double> spacing = spacingsFor(levels, base_mm);
  const auto at_levels = fitBlurKernels(3, 12, 1.0f, spacing);
  const glm::dvec3 reference = profileFitResidual(fixed);
  const glm::dvec3 fitted = profileFitResidual(at_levels, spacing);
  const glm::dvec3 ignored = profileFitResidual(fixed, spacing);  // levels not paid for
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(fitted[c], reference[c], 2e-3) << c;
    EXPECT_GT(ignored[c], reference[c] + 2e-3) << c;
  }
  // The levels' share comes out of the passes: each coarse pass adds less than the fixed one.
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    EXPECT_LT(at_levels[k].variance_mm2.x, fixed[k].variance_mm2.x) << k;
  }
}

TEST(BlurLevelsRowModel, AllAtLevelZeroIsTheFixedRowModel) {
  const auto kernels = fitBlurKernels(3, 12);
  std::vector<double> row(200);
  for (std::size_t i = 0; i < row.size(); ++i) row[i] = i < 97 ? 0.1 : 1.0;
  const auto fixed = blurLightMapRow(kernels, row, 0.117);
  const auto stages = blurLightMapRowStages(kernels, row, 0.117, {0, 0, 0});
  const auto summed = sumStages(kernels, stages);
  for (std::size_t i = 0; i < row.size(); ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(summed[i][c], fixed[i][c], 1e-12) << i;
  }
}

// --- On the GPU -----------------------------------------------------------------------------

// The blurred stage at texel x of `level` (size n, read back whole: row y only) at the base's
// texel centre i: what the final pass's bilinear lookup of the level reads there.
double readBack(const std::vector<float>& level, int alloc_width, int n, int y, int scale, int i,
                int channel) {
  const double x = std::clamp((i + 0.5) / scale - 0.5, 0.0, n - 1.0);
  const int j = std::min(static_cast<int>(std::floor(x)), n - 1), k = std::min(j + 1, n - 1);
  const double f = x - j;
  auto at = [&](int t) {
    return static_cast<double>(
        level[(static_cast<std::size_t>(y) * alloc_width + t) * 4 + channel]);
  };
  return (1.0 - f) * at(j) + f * at(k);
}

class BlurLevelsGpuTest : public test::GlTest {
 protected:
  void SetUp() override {
    test::GlTest::SetUp();
    if (IsSkipped()) return;
    blur_ = std::make_unique<PoissonBlurPass>(true);
    downsample_ = std::make_unique<DownsamplePass>(true);
  }
  std::unique_ptr<PoissonBlurPass> blur_;
  std::unique_ptr<DownsamplePass> downsample_;
};

TEST_F(BlurLevelsGpuTest, AStageAtACoarseLevelMatchesItAtFullResolutionOnTheSlabsEdge) {
  // The slab (builtin:slab) at a 512 light map: 0.25 mm texels; stage 0 is its hard shadow
  // edge (dark x < 0, lit x > 0, the closed form's input), the stretch map the slab's own.
  constexpr int kBase = 512;
  const SlabSceneOptions options;
  const Scene slab = makeSlabScene(options);
  const SlabEdgeGeometry geometry = slabEdgeGeometry(options);
  MeshBuffer mesh = uploadMesh(slab.objects[0].mesh);
  MeshDraw draw;
  draw.mesh = &mesh;
  RenderTarget stretch(kBase, kBase, formats::kRgba8, DepthAttachment::kNone, "slab stretch",
                       {GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE});
  StretchMapPass().run(stretch, {draw});
  const std::vector<std::uint8_t> stretch_bytes = stretch.readRgba8();
  const int row_y = kBase / 2;
  const double mm_per_texel = decodeMmPerTexel(
      stretch_bytes[(static_cast<std::size_t>(row_y) * kBase + kBase / 2) * 4] / 255.0f);
  ASSERT_NEAR(mm_per_texel, geometry.size_mm / (kBase * (geometry.uv_max.x - geometry.uv_min.x)),
              0.03 * mm_per_texel);  // the 8-bit log encoding's step

  // Stage 0, and the row the CPU model blurs: the slab's covered texels of one row.
  std::vector<float> stage0(static_cast<std::size_t>(kBase) * kBase * 4, 0.0f);
  int first = -1, last = -1;
  for (int y = 0; y < kBase; ++y) {
    for (int x = 0; x < kBase; ++x) {
      const glm::dvec2 uv((x + 0.5) / kBase, (y + 0.5) / kBase);
      if (uv.x < geometry.uv_min.x || uv.x > geometry.uv_max.x ||
          uv.y < std::min(geometry.uv_min.y, geometry.uv_max.y) ||
          uv.y > std::max(geometry.uv_min.y, geometry.uv_max.y))
        continue;
      float* t = &stage0[(static_cast<std::size_t>(y) * kBase + x) * 4];
      const float lit = slabAcrossEdgeMmFromUv(geometry, uv) > 0.0 ? 1.0f : 0.0f;
      t[0] = t[1] = t[2] = lit;
      t[3] = 1.0f;
      if (y == row_y) {
        if (first < 0) first = x;
        last = x;
      }
    }
  }
  ASSERT_EQ(first % 4, 0);  // the level-2 blocks of the row model and the GPU coincide
  std::vector<double> row;
  for (int x = first; x <= last; ++x) {
    row.push_back(stage0[(static_cast<std::size_t>(row_y) * kBase + x) * 4]);
  }

  const auto fixed = fitBlurKernels(3, 12);
  const std::vector<int> levels = levelsBySigma(fixed, mm_per_texel, 4);
  ASSERT_EQ(levels, (std::vector<int>{0, 1, 2}));
  // Both pipelines fitted for what they do: every stage at level 0, or at its level.
  const auto full_kernels = fitBlurKernels(3, 12, 1.0f, spacingsFor({0, 0, 0}, mm_per_texel));
  const auto level_kernels = fitBlurKernels(3, 12, 1.0f, spacingsFor(levels, mm_per_texel));

  BlurInputs inputs;
  inputs.stretch_map = &stretch.texture();
  inputs.stretch_size = kBase;
  auto target = [&](const char* label) {
    return RenderTarget(kBase, kBase, formats::kRgba16f, DepthAttachment::kNone, label);
  };
  RenderTarget source = target("stage 0");
  source.uploadRgbaFloat(stage0);
  // Full resolution: three passes at 512.
  RenderTarget full[3] = {target("full 1"), target("full 2"), target("full 3")};
  std::vector<std::vector<float>> full_stages;
  for (int k = 0; k < 3; ++k) {
    blur_->run(k == 0 ? source : full[k - 1], kBase, full[k], kBase, full_kernels[k], inputs,
               k == 0 ? 2 : 0);
    full_stages.push_back(full[k].readRgbaFloat());
  }
  // At levels: each pass's source downsampled to its level first (targets all allocated at
  // the base size and used over a viewport, as the renderer's are).
  RenderTarget downsampled[2] = {target("downsampled a"), target("downsampled b")};
  RenderTarget staged[3] = {target("level 1"), target("level 2"), target("level 3")};
  std::vector<std::vector<float>> level_stages;
  const RenderTarget* previous = &source;
  int previous_size = kBase;
  for (int k = 0; k < 3; ++k) {
    const int size = kBase >> levels[k];
    int d = 0;
    while (previous_size > size) {
      downsample_->run(*previous, previous_size, downsampled[d]);
      previous = &downsampled[d];
      previous_size /= 2;
      d = 1 - d;
    }
    // The first pass at each level dilates, so the final pass's lookups at seams see skin.
    blur_->run(*previous, previous_size, staged[k], size, level_kernels[k], inputs,
               k == 0 || levels[k] != levels[k - 1] ? 2 : 0);
    level_stages.push_back(staged[k].readRgbaFloat());
    previous = &staged[k];
    previous_size = size;
  }
  const auto model = blurLightMapRowStages(level_kernels, row, mm_per_texel, levels);
  const auto full_model = blurLightMapRowStages(full_kernels, row, mm_per_texel, {0, 0, 0});

  // Tolerances, as a share of the edge's step (1):
  // - GPU against its row model: the same arithmetic, stored as fp16 (2^-11 relative) after
  //   each pass; 3e-3.
  // - level L against level 0, per stage: both are fitted to the same variance as read back,
  //   so what differs is shape. Aliasing is not it: a stage of sigma >= h_L has its spectrum
  //   at Nyquist below exp(-pi^2 / 2) = 0.7% of the step's, and what folds back of a step's
  //   spectrum (1 / f times that Gaussian) beyond Nyquist is ~1e-4. Linear reconstruction is:
  //   it misses a curve by up to h^2 / 8 |E''|, and an edge blurred by sigma has
  //   max |E''| = 1 / (sigma^2 sqrt(2 pi e)); the fit pays the mean of that (the variance),
  //   not its shape. So stage k may differ by h_L^2 / (8 sigma_k^2 sqrt(2 pi e)), plus 1e-3
  //   for the fp16 stores of both chains: 2.3% for stage 2 (sigma 1.17 texels of level 1),
  //   1.0% for stage 3 (1.8 texels of level 2), fp16 only for stage 1 (level 0 in both).
  double worst_model = 0.0;
  double cumulative_variance = 0.0;
  for (int k = 0; k < 3; ++k) {
    cumulative_variance += fixed[k].variance_mm2.x;
    const int n = kBase >> levels[k], scale = 1 << levels[k];
    const double h = mm_per_texel * scale;
    const double tolerance =
        (levels[k] == 0 ? 0.0 : h * h / (8.0 * cumulative_variance * std::sqrt(2.0 * M_PI * M_E))) +
        1e-3;
    double worst_levels = 0.0, worst_levels_model = 0.0;
    for (int x = first; x <= last; ++x) {
      const double across = slabAcrossEdgeMmFromUv(geometry, {(x + 0.5) / kBase, 0.5});
      if (std::abs(across) > 25.0) continue;  // the slab's ends are 60 mm away
      for (int c = 0; c < 3; ++c) {
        const double at_level =
            readBack(level_stages[k], kBase, n, row_y >> levels[k], scale, x, c);
        const double at_full =
            full_stages[k][(static_cast<std::size_t>(row_y) * kBase + x) * 4 + c];
        const double modelled = model[k + 1][static_cast<std::size_t>(x - first)][c];
        const double full_modelled = full_model[k + 1][static_cast<std::size_t>(x - first)][c];
        worst_model = std::max(
            {worst_model, std::abs(at_level - modelled), std::abs(at_full - full_modelled)});
        worst_levels = std::max(worst_levels, std::abs(at_level - at_full));
        worst_levels_model = std::max(worst_levels_model, std::abs(modelled - full_modelled));
      }
    }
    std::printf(
        "slab edge, stage %d at level %d (%.3f mm texels, sigma %.2f texels): level vs "
        "full %.2e on the GPU, %.2e in the row model, tolerance %.2e\n",
        k + 1, levels[k], h, std::sqrt(cumulative_variance) / h, worst_levels, worst_levels_model,
        tolerance);
    EXPECT_LT(worst_levels, tolerance) << "stage " << k + 1;
    EXPECT_LT(worst_levels_model, tolerance) << "stage " << k + 1;
  }
  std::printf("slab edge: GPU vs its row model %.2e\n", worst_model);
  EXPECT_LT(worst_model, 3e-3);
}

// Random smooth-ish content on a chart with gutters, premultiplied, plus a hard step: what a
// light map holds.
std::vector<float> chartContent(int size, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.2f, 1.0f);
  const glm::vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
  std::vector<float> v(static_cast<std::size_t>(size) * size * 4, 0.0f);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      // The chart reaches the used square's right and top edges, so taps and dilation there
      // would read past them if not clamped.
      const bool chart = x >= 6 && y >= 5 && !(x > 20 && x < 28);
      if (!chart) continue;
      float* t = &v[(static_cast<std::size_t>(y) * size + x) * 4];
      const glm::vec3 c = (x < 40 ? a : b) * (0.6f + 0.4f * std::sin(0.2f * y));
      t[0] = c.r, t[1] = c.g, t[2] = c.b, t[3] = 1.0f;
    }
  }
  return v;
}

// `content` (size x size) placed in the corner of an allocation of `alloc`, the rest garbage.
std::vector<float> inCorner(const std::vector<float>& content, int size, int alloc, float garbage) {
  std::vector<float> v(static_cast<std::size_t>(alloc) * alloc * 4, garbage);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      for (int c = 0; c < 4; ++c) {
        v[(static_cast<std::size_t>(y) * alloc + x) * 4 + c] =
            content[(static_cast<std::size_t>(y) * size + x) * 4 + c];
      }
    }
  }
  return v;
}

Texture2D stretchTexture(int used, int alloc, std::uint8_t garbage_mm) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(alloc) * alloc * 4);
  for (int y = 0; y < alloc; ++y) {
    for (int x = 0; x < alloc; ++x) {
      std::uint8_t* s = &bytes[(static_cast<std::size_t>(y) * alloc + x) * 4];
      const bool inside = x < used && y < used;
      const bool chart = x >= 6 && y >= 5 && !(x > 20 && x < 28);
      s[0] = s[1] = inside ? 120 : garbage_mm;  // ~0.6 mm per texel inside
      s[2] = 0;
      s[3] = !inside || chart ? 255 : 0;
    }
  }
  return Texture2D(alloc, alloc, formats::kRgba8, bytes.data(),
                   {GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE}, "viewport test stretch");
}

TEST_F(BlurLevelsGpuTest, APassIntoAViewportEqualsThePassOnATargetOfExactlyThatSize) {
  // Same level (64 in 96) and a pass reading a finer level (64 in 96 -> 32 in 80), with a
  // dilation and wide taps that reach the used squares' edges; outside them, stale values of
  // 1000 that any leak would show.
  constexpr int kUsed = 64, kAlloc = 96;
  const auto content = chartContent(kUsed, 7);
  BlurPassKernel kernel = fitBlurKernels(1, 12)[0];
  kernel.radius_mm = 6.0f * decodeMmPerTexel(120 / 255.0f);
  for (int target_used : {64, 32}) {
    const int target_alloc = target_used == 64 ? kAlloc : 80;
    // Exact sizes.
    RenderTarget exact_source(kUsed, kUsed, formats::kRgba16f, DepthAttachment::kNone, "src");
    RenderTarget exact_target(target_used, target_used, formats::kRgba16f, DepthAttachment::kNone,
                              "dst");
    exact_source.uploadRgbaFloat(content);
    const Texture2D exact_stretch = stretchTexture(kUsed, kUsed, 0);
    BlurInputs exact_inputs;
    exact_inputs.stretch_map = &exact_stretch;
    blur_->run(exact_source, kUsed, exact_target, target_used, kernel, exact_inputs, 3);
    const auto expected = exact_target.readRgbaFloat();
    // Viewports of larger allocations.
    RenderTarget source(kAlloc, kAlloc, formats::kRgba16f, DepthAttachment::kNone, "src vp");
    RenderTarget target(target_alloc, target_alloc, formats::kRgba16f, DepthAttachment::kNone,
                        "dst vp");
    source.uploadRgbaFloat(inCorner(content, kUsed, kAlloc, 1000.0f));
    target.uploadRgbaFloat(
        std::vector<float>(static_cast<std::size_t>(target_alloc) * target_alloc * 4, 1000.0f));
    const Texture2D stretch = stretchTexture(kUsed, kAlloc, 40);
    BlurInputs inputs;
    inputs.stretch_map = &stretch;
    inputs.stretch_size = kUsed;
    blur_->run(source, kUsed, target, target_used, kernel, inputs, 3);
    const auto got = target.readRgbaFloat();
    float worst = 0.0f;
    for (int y = 0; y < target_alloc; ++y) {
      for (int x = 0; x < target_alloc; ++x) {
        const float* g = test::texel(got, target_alloc, x, y);
        if (x >= target_used || y >= target_used) {
          for (int c = 0; c < 4; ++c) ASSERT_EQ(g[c], 1000.0f) << "drawn outside the viewport";
          continue;
        }
        const float* e = test::texel(expected, target_used, x, y);
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(g[c] - e[c]));
      }
    }
    // Only the texture coordinates' rounding differs (1/96 against 1/64 per texel).
    EXPECT_LT(worst, 2e-3f) << "target " << target_used;
  }
}

TEST_F(BlurLevelsGpuTest, TheStretchMapAtAViewportIsTheStretchMapOfThatSize) {
  // mm per texel of a 128 raster, whether the target is 128 or a corner of 192.
  const Scene slab = makeSlabScene();
  MeshBuffer mesh = uploadMesh(slab.objects[0].mesh);
  MeshDraw draw;
  draw.mesh = &mesh;
  const SamplerState nearest{GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE};
  RenderTarget exact(128, 128, formats::kRgba8, DepthAttachment::kNone, "exact", nearest);
  RenderTarget corner(192, 192, formats::kRgba8, DepthAttachment::kNone, "corner", nearest);
  corner.uploadRgba8(std::vector<std::uint8_t>(192 * 192 * 4, 77));
  StretchMapPass pass;
  pass.run(exact, {draw});
  pass.run(corner, 128, {draw});
  const auto e = exact.readRgba8();
  const auto c = corner.readRgba8();
  for (int y = 0; y < 192; ++y) {
    for (int x = 0; x < 192; ++x) {
      for (int ch = 0; ch < 4; ++ch) {
        const std::uint8_t got = c[(static_cast<std::size_t>(y) * 192 + x) * 4 + ch];
        if (x >= 128 || y >= 128) {
          ASSERT_EQ(got, 77) << "written outside the viewport at " << x << "," << y;
        } else {
          ASSERT_EQ(got, e[(static_cast<std::size_t>(y) * 128 + x) * 4 + ch]) << x << "," << y;
        }
      }
    }
  }
}

TEST_F(BlurLevelsGpuTest, TheCullMaskAtAViewportKeepsTheSameTexelsAsAtExactSize) {
  // A quad over uv [0.25, 0.75] facing the camera: its texels are kept, the rest culled.
  constexpr int kUsed = 64, kAlloc = 96;
  const Mesh quad = test::makeQuad(0.2f, 0.0f, 0.25f, 0.75f);
  MeshBuffer buffer = uploadMesh(quad);
  MeshDraw draw;
  draw.mesh = &buffer;
  CullPass cull;
  const auto content = chartContent(kUsed, 11);
  BlurPassKernel kernel = fitBlurKernels(1, 12)[0];
  kernel.radius_mm = 4.0f * decodeMmPerTexel(120 / 255.0f);
  auto blurred = [&](int alloc) {
    RenderTarget source(alloc, alloc, formats::kRgba16f, DepthAttachment::kNone, "src");
    RenderTarget target(alloc, alloc, formats::kRgba16f, DepthAttachment::kRenderbuffer24, "dst");
    source.uploadRgbaFloat(inCorner(content, kUsed, alloc, 1000.0f));
    target.uploadRgbaFloat(std::vector<float>(static_cast<std::size_t>(alloc) * alloc * 4, -1.0f));
    const Texture2D stretch = stretchTexture(kUsed, alloc, 40);
    cull.run(target, kUsed, {draw}, false, glm::vec3(0.0f, 0.0f, 1.0f), 0.0f);
    BlurInputs inputs;
    inputs.stretch_map = &stretch;
    inputs.stretch_size = kUsed;
    blur_->run(source, kUsed, target, kUsed, kernel, inputs, 0, true);
    return target.readRgbaFloat();
  };
  const auto exact = blurred(kUsed);
  const auto viewport = blurred(kAlloc);
  int kept = 0;
  for (int y = 0; y < kUsed; ++y) {
    for (int x = 0; x < kUsed; ++x) {
      const float* e = test::texel(exact, kUsed, x, y);
      const float* g = test::texel(viewport, kAlloc, x, y);
      const bool in_quad = x >= 16 && x < 48 && y >= 16 && y < 48;
      if (!in_quad) {
        ASSERT_EQ(e[3], -1.0f) << x << "," << y << " culled texel was written";
        ASSERT_EQ(g[3], -1.0f) << x << "," << y << " culled texel was written (viewport)";
        continue;
      }
      ++kept;
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(g[c], e[c], 2e-3f) << x << "," << y;
    }
  }
  EXPECT_EQ(kept, 32 * 32);
}

}  // namespace
}  // namespace skin
