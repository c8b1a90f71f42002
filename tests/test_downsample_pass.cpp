// Issue 14: the light map's coarser levels. Each is the coverage-weighted 2x2 mean of the one
// above it, so a constant chart stays constant up to its border texels, gutters add no black,
// and two charts stay apart as long as their gutter is at least 2^level - 1 texels wide.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "gl_test_env.hpp"
#include "passes/downsample_pass.hpp"
#include "scene/default_head.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

// A light map as the irradiance pass leaves it: premultiplied by coverage, a = 1 on a chart,
// 0 in gutters; `value(x, y)` is the chart's colour there, `covered(x, y)` says where.
std::vector<float> lightMap(int size, const std::function<bool(int, int)>& covered,
                            const std::function<glm::vec3(int, int)>& value) {
  std::vector<float> v(static_cast<std::size_t>(size) * size * 4, 0.0f);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      if (!covered(x, y)) continue;
      float* t = &v[(static_cast<std::size_t>(y) * size + x) * 4];
      const glm::vec3 c = value(x, y);
      t[0] = c.r, t[1] = c.g, t[2] = c.b, t[3] = 1.0f;
    }
  }
  return v;
}

class DownsamplePassTest : public test::GlTest {
 protected:
  // Levels 1..count of `base` (size `size`), each read back over its used square. Each level
  // lives in an allocation twice its size (a viewport, as the renderer's levels are), filled
  // with garbage first so a read outside the used square would show.
  std::vector<std::vector<float>> levels(const std::vector<float>& base, int size, int count) {
    if (!pass_) pass_ = std::make_unique<DownsamplePass>(true);
    std::vector<RenderTarget> targets;
    targets.emplace_back(size, size, formats::kRgba16f, DepthAttachment::kNone, "level 0");
    targets.back().uploadRgbaFloat(base);
    for (int l = 1; l <= count; ++l) {
      const int alloc = size >> (l - 1);
      targets.emplace_back(alloc, alloc, formats::kRgba16f, DepthAttachment::kNone,
                           "level " + std::to_string(l));
      targets.back().uploadRgbaFloat(
          std::vector<float>(static_cast<std::size_t>(alloc) * alloc * 4, 1000.0f));
    }
    std::vector<std::vector<float>> out;
    for (int l = 1; l <= count; ++l) {
      const int source_size = size >> (l - 1), alloc = source_size;
      pass_->run(targets[l - 1], source_size, targets[l]);
      const std::vector<float> whole = targets[l].readRgbaFloat();
      const int level_size = source_size / 2;
      std::vector<float> used(static_cast<std::size_t>(level_size) * level_size * 4);
      for (int y = 0; y < alloc; ++y) {
        for (int x = 0; x < alloc; ++x) {
          const float* t = &whole[(static_cast<std::size_t>(y) * alloc + x) * 4];
          if (x >= level_size || y >= level_size) {
            for (int c = 0; c < 4; ++c) EXPECT_EQ(t[c], 1000.0f) << "written outside the level";
            continue;
          }
          for (int c = 0; c < 4; ++c)
            used[(static_cast<std::size_t>(y) * level_size + x) * 4 + c] = t[c];
        }
      }
      out.push_back(std::move(used));
    }
    return out;
  }
  std::unique_ptr<DownsamplePass> pass_;
};

TEST_F(DownsamplePassTest, AConstantChartStaysConstantAndItsBorderTexelsKeepTheChartsValue) {
  constexpr int kSize = 128;
  // A disc and a bar: borders at every angle and partial blocks of every kind.
  auto covered = [](int x, int y) {
    const float dx = x + 0.5f - 50.0f, dy = y + 0.5f - 60.0f;
    return dx * dx + dy * dy < 33.0f * 33.0f || (x >= 85 && x < 119 && y >= 13 && y < 101);
  };
  const glm::vec3 c(0.8f, 0.5f, 0.3f);
  const auto base = lightMap(kSize, covered, [&](int, int) { return c; });
  const auto out = levels(base, kSize, 5);
  for (int l = 1; l <= 5; ++l) {
    const int n = kSize >> l, block = 1 << l;
    int border = 0;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        // The exact share of the block's texels on the chart.
        int inside = 0;
        for (int by = 0; by < block; ++by)
          for (int bx = 0; bx < block; ++bx) inside += covered(x * block + bx, y * block + by);
        const float coverage = static_cast<float>(inside) / static_cast<float>(block * block);
        const float* t = test::texel(out[l - 1], n, x, y);
        ASSERT_NEAR(t[3], coverage, 1e-3f) << "level " << l << " texel " << x << "," << y;
        if (inside == 0) {
          for (int ch = 0; ch < 3; ++ch) ASSERT_EQ(t[ch], 0.0f) << l << ": " << x << "," << y;
          continue;
        }
        border += inside < block * block;
        // Coverage divided out, the value is the chart's: no gutter black pulled in.
        for (int ch = 0; ch < 3; ++ch) {
          ASSERT_NEAR(t[ch] / t[3], c[ch], 2e-3f)
              << "level " << l << " texel " << x << "," << y << " coverage " << coverage;
        }
      }
    }
    EXPECT_GT(border, 4) << "level " << l << " has no border texels to check";
  }
}

// Two charts of different constants side by side with a gutter of `gutter` texels between
// them, in bands of 16 rows, each band's gutter starting one texel further right, so every
// alignment of the gutter against a level's blocks (down to level 4) occurs.
struct TwoCharts {
  static constexpr int kSize = 256;
  int gutter = 0;
  int gutterStart(int y) const { return 100 + y / 16; }
  bool chartA(int x, int y) const { return x >= 8 && x < gutterStart(y); }
  bool chartB(int x, int y) const { return x >= gutterStart(y) + gutter && x < 248; }
};

// Chart A is pure red, chart B pure green (blue differs too): the largest share of the other
// chart's colour in any texel of `level`, 0 when no texel mixes the two.
float worstMix(const std::vector<float>& level, int n) {
  float worst = 0.0f;
  for (int i = 0; i < n * n; ++i) {
    const float* t = &level[static_cast<std::size_t>(i) * 4];
    if (t[3] <= 0.0f) continue;
    worst = std::max(worst, std::min(t[0], t[1]) / t[3]);
  }
  return worst;
}

TEST_F(DownsamplePassTest, TwoChartsWithAGutterOfTwoToTheLevelMinusOneTexelsNeverMix) {
  // A block of 2^L texels holds texels of both charts only if it spans the gutter and one
  // texel either side: gutter <= 2^L - 2. So 2^L - 1 is the narrowest gutter that is safe at
  // level L, whatever its alignment; with 2^L - 2 some alignment mixes (the control).
  const glm::vec3 a(1.0f, 0.0f, 0.25f), b(0.0f, 1.0f, 0.5f);
  for (int l = 1; l <= 4; ++l) {
    for (int gutter : {(1 << l) - 1, (1 << l) - 2}) {
      if (gutter < 1) continue;
      TwoCharts charts;
      charts.gutter = gutter;
      const auto base = lightMap(
          TwoCharts::kSize,
          [&](int x, int y) { return charts.chartA(x, y) || charts.chartB(x, y); },
          [&](int x, int y) { return charts.chartA(x, y) ? a : b; });
      const auto out = levels(base, TwoCharts::kSize, l);
      for (int checked = 1; checked <= l; ++checked) {
        const float mix = worstMix(out[checked - 1], TwoCharts::kSize >> checked);
        if (gutter >= (1 << checked) - 1) {
          EXPECT_EQ(mix, 0.0f) << "gutter " << gutter << " mixed at level " << checked;
        } else if (checked == l) {
          EXPECT_GT(mix, 0.1f) << "gutter " << gutter << " should mix at level " << checked;
        }
      }
    }
  }
}

TEST_F(DownsamplePassTest, TheDefaultHeadsAtlasKeepsItsChartsApartDownToLevelFourAt1024) {
  // The atlas's 16-texel gutters at 1024 (scene/head/head_atlas.cpp) are >= 2^4 - 1: levels
  // down to 64^2 never mix charts when the undilated irradiance is downsampled.
  constexpr int kSize = 1024;
  // Each chart's rectangle (scene/default_head.hpp): a superset of the texels its skin
  // covers, so the gutters between them are the atlas's narrowest, 16 texels.
  std::vector<int> chart(static_cast<std::size_t>(kSize) * kSize, -1);
  for (int id = 0; id < 6; ++id) {
    const ChartRect r = defaultHeadChart(static_cast<HeadChart>(id));
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const glm::vec2 uv((x + 0.5f) / kSize, (y + 0.5f) / kSize);
        if (uv.x < r.origin.x || uv.y < r.origin.y || uv.x > r.origin.x + r.size.x ||
            uv.y > r.origin.y + r.size.y)
          continue;
        int& c = chart[static_cast<std::size_t>(y) * kSize + x];
        ASSERT_EQ(c, -1) << "charts overlap at " << x << "," << y;
        c = id;
      }
    }
  }
  // Each chart's texels hold its id in red. No block of a level spans two charts (checked on
  // the atlas itself below), so each level texel must hold exactly its block's id: anything
  // else would be gutter black or a neighbour pulled in.
  const auto base = lightMap(
      kSize, [&](int x, int y) { return chart[static_cast<std::size_t>(y) * kSize + x] >= 0; },
      [&](int x, int y) {
        return glm::vec3(static_cast<float>(chart[static_cast<std::size_t>(y) * kSize + x]), 1.0f,
                         0.0f);
      });
  const auto out = levels(base, kSize, 4);
  for (int l = 1; l <= 4; ++l) {
    const int n = kSize >> l, block = 1 << l;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        int id = -1;
        bool mixed = false;
        for (int by = 0; by < block; ++by) {
          for (int bx = 0; bx < block; ++bx) {
            const int c = chart[static_cast<std::size_t>(y * block + by) * kSize + x * block + bx];
            if (c < 0) continue;
            mixed |= id >= 0 && c != id;
            id = c;
          }
        }
        ASSERT_FALSE(mixed) << "level " << l << " block " << x << "," << y << " spans two charts";
        const float* t = test::texel(out[l - 1], n, x, y);
        if (id < 0) {
          ASSERT_EQ(t[3], 0.0f);
        } else {
          ASSERT_NEAR(t[0] / t[3], static_cast<float>(id), 2e-3f) << l << ": " << x << "," << y;
        }
      }
    }
  }
  // One level further, 32-texel blocks, some block does span two charts: level 4 is the limit.
  bool mixes_at_level_5 = false;
  for (int by = 0; by < kSize && !mixes_at_level_5; by += 32) {
    for (int bx = 0; bx < kSize && !mixes_at_level_5; bx += 32) {
      int id = -1;
      for (int y = by; y < by + 32; ++y) {
        for (int x = bx; x < bx + 32; ++x) {
          const int c = chart[static_cast<std::size_t>(y) * kSize + x];
          if (c < 0) continue;
          mixes_at_level_5 |= id >= 0 && c != id;
          id = c;
        }
      }
    }
  }
  EXPECT_TRUE(mixes_at_level_5);
}

TEST_F(DownsamplePassTest, RefusesAnOddOrOversizedSource) {
  pass_ = std::make_unique<DownsamplePass>(true);
  RenderTarget a(64, 64, formats::kRgba16f, DepthAttachment::kNone, "a");
  RenderTarget b(64, 64, formats::kRgba16f, DepthAttachment::kNone, "b");
  EXPECT_THROW(pass_->run(a, 63, b), GlError);
  EXPECT_THROW(pass_->run(a, 128, b), GlError);
}

}  // namespace
}  // namespace skin
