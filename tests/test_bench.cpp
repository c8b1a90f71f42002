// The bench as a library: the sweep is one factor at a time around `high`, the Pareto front
// is the set of undominated (time, PSNR) points, and a quick run on a real context gives one
// finite row per configuration with the reference error and the fetch-rate yardstick.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "bench/bench_report.hpp"
#include "bench/bench_sweep.hpp"
#include "config/board_catalog.hpp"
#include "gl_test_env.hpp"
#include "scene/default_head.hpp"

namespace skin {
namespace {

GlCapabilities fakeCaps() {
  GlCapabilities caps;
  caps.max_texture_size = 16384;
  caps.max_renderbuffer_size = 16384;
  caps.half_float_render_targets = true;
  return caps;
}

// --- Pareto front -------------------------------------------------------------------------

TEST(ParetoFront, KeepsExactlyTheUndominatedPoints) {
  // By hand: (10, 30) is beaten by (8, 31); (20, 35) by (15, 36); (40, 36) by (15, 36).
  const std::vector<TradePoint> points = {{5, 25},  {8, 31},  {10, 30}, {15, 36},
                                          {20, 35}, {40, 36}, {60, 40}};
  const std::vector<bool> expected = {true, true, false, true, false, false, true};
  EXPECT_EQ(paretoFront(points), expected);
}

TEST(ParetoFront, TiesAndNonFiniteValues) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  // Two identical points do not dominate each other; equal time with higher PSNR does.
  EXPECT_EQ(paretoFront({{10, 30}, {10, 30}}), (std::vector<bool>{true, true}));
  EXPECT_EQ(paretoFront({{10, 30}, {10, 31}}), (std::vector<bool>{false, true}));
  EXPECT_EQ(paretoFront({{10, 30}, {9, 30}}), (std::vector<bool>{false, true}));
  // NaN is never on the front and hides nothing; an exact image (+Inf dB) beats any PSNR.
  EXPECT_EQ(paretoFront({{10, nan}, {20, 30}}), (std::vector<bool>{false, true}));
  EXPECT_EQ(paretoFront({{nan, 50}, {20, 30}}), (std::vector<bool>{false, true}));
  EXPECT_EQ(paretoFront({{10, inf}, {20, 50}}), (std::vector<bool>{true, false}));
  EXPECT_TRUE(paretoFront({}).empty());
}

// --- The sweep's design -------------------------------------------------------------------

TEST(BenchSweep, OneFactorAtATimeAroundHighPlusEveryPreset) {
  const BoardConfig board = resolveBoardConfig("generic-mesa");
  std::vector<std::string> notes;
  const std::vector<BenchConfig> configs = designSweep(board, fakeCaps(), {}, &notes);
  RenderSettings high;
  applyBoard(board, &high);
  applyPreset(board.preset("high"), &high);
  std::set<std::string> presets, labels;
  for (const BenchConfig& c : configs) {
    EXPECT_TRUE(labels.insert(c.label).second) << "duplicate label " << c.label;
    EXPECT_EQ(c.settings.width, board.output_width);
    EXPECT_EQ(c.settings.height, board.output_height);
    if (c.axis == "preset") {
      presets.insert(c.label);
      continue;
    }
    if (c.axis == "candidates") {
      // The cheap corner: light map, pass count and 8 taps set together.
      EXPECT_EQ(c.settings.poisson_taps, 8) << c.label;
      EXPECT_LE(c.settings.light_map_size, 1024) << c.label;
      EXPECT_GE(c.settings.blur_passes, 1) << c.label;
      continue;
    }
    // Exactly the named factor differs from high.
    const RenderSettings& s = c.settings;
    const bool technique = s.technique != high.technique;
    const bool size = s.light_map_size != high.light_map_size;
    const bool passes = s.blur_passes != high.blur_passes;
    const bool taps = s.poisson_taps != high.poisson_taps;
    const bool format = s.light_map_format != high.light_map_format;
    EXPECT_EQ(technique + size + passes + taps + format, c.axis == "culling" ? 0 : 1) << c.label;
    if (c.axis == "technique") {
      EXPECT_TRUE(technique) << c.label;
    }
    if (c.axis == "light_map_size") {
      EXPECT_TRUE(size) << c.label;
    }
    if (c.axis == "blur_passes") {
      EXPECT_TRUE(passes) << c.label;
    }
    if (c.axis == "taps") {
      EXPECT_TRUE(taps) << c.label;
    }
    if (c.axis == "format") {
      EXPECT_TRUE(format) << c.label;
    }
  }
  EXPECT_EQ(presets, (std::set<std::string>{"low", "medium", "high"}));
  EXPECT_TRUE(labels.count("plain"));
  for (const char* l :
       {"lightmap 128", "lightmap 2048", "passes 0", "passes 8", "taps 4", "taps 32", "rgba8"}) {
    EXPECT_TRUE(labels.count(l)) << l;
  }
  EXPECT_FALSE(labels.count("lightmap 1024")) << "high's own value is the high row";
  Technique preintegrated{};
  if (!parseTechnique("preintegrated", &preintegrated)) {
    EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& n) {
      return n.find("preintegrated: not built") != std::string::npos;
    }));
  } else {
    EXPECT_TRUE(labels.count("preintegrated"));
  }
}

TEST(BenchSweep, LeavesOutWhatTheContextCannotRun) {
  const BoardConfig board = resolveBoardConfig("generic-mesa");
  GlCapabilities caps = fakeCaps();
  caps.max_texture_size = 1024;
  caps.half_float_render_targets = false;  // auto is then RGBA8, and RGBA16F is not offered
  std::vector<std::string> notes;
  for (const BenchConfig& c : designSweep(board, caps, {}, &notes)) {
    EXPECT_LE(c.settings.light_map_size, 1024) << c.label;
    EXPECT_NE(c.settings.light_map_format, LightMapFormatPreference::kRgba16f) << c.label;
    EXPECT_NE(c.label, "rgba8") << "auto already is RGBA8 here";
  }
  EXPECT_GE(notes.size(), 2u);
}

TEST(BenchSweep, AnchorsOnTheRichestPresetWhenThereIsNoHigh) {
  BoardConfig board = resolveBoardConfig("generic-mesa");
  board.presets.pop_back();  // low, medium
  BenchOptions quick;
  quick.quick = true;
  const std::vector<BenchConfig> configs = designSweep(board, fakeCaps(), quick);
  const QualityPreset& medium = board.preset("medium");
  for (const BenchConfig& c : configs) {
    if (c.axis == "technique") {
      EXPECT_EQ(c.settings.light_map_size, medium.light_map_size);
    }
    EXPECT_EQ(c.settings.width, 200) << "quick runs are small";
  }
}

// --- A quick run on the live context ------------------------------------------------------

class BenchRun : public test::GlTest {};

TEST_F(BenchRun, QuickRunGivesFiniteRowsForEveryConfiguration) {
  // generic-mesa with its light maps shrunk, so the run fits a test's time on llvmpipe.
  BoardConfig board = resolveBoardConfig("generic-mesa");
  for (QualityPreset& p : board.presets) {
    p.light_map_size = std::min(p.light_map_size / 4, 256);
    p.shadow_map_size = 256;
  }
  BenchOptions options;
  options.quick = true;
  options.frames = 2;
  options.warmup = 1;
  options.width = 96;
  options.height = 64;
  options.reference_spacing_mm = 2.0;
  options.cache_dir = (std::filesystem::temp_directory_path() / "skin-bench-test-cache").string();
  int started = 0, finished = 0;
  BenchCallbacks callbacks;
  callbacks.on_config = [&](int, int, const BenchConfig&, const BenchRow* row) {
    (row ? finished : started)++;
  };
  const Scene scene = makeDefaultHeadScene();
  const BenchReport report = runBench(caps(), scene, board, options, callbacks);

  const std::vector<BenchConfig> configs = designSweep(board, caps(), options);
  ASSERT_EQ(report.rows.size(), configs.size());
  EXPECT_EQ(started, static_cast<int>(configs.size()));
  EXPECT_EQ(finished, static_cast<int>(configs.size()));
  EXPECT_EQ(report.gl_renderer, caps().renderer);
  EXPECT_FALSE(report.timing_method.empty());
  ASSERT_GE(report.anchor_row, 0);
  EXPECT_EQ(report.rows[report.anchor_row].config.label, "high");
  EXPECT_DOUBLE_EQ(report.rows[report.anchor_row].time_ratio, 1.0);
  EXPECT_GT(report.head_pixels, 500u);

  int on_front = 0;
  for (const BenchRow& r : report.rows) {
    SCOPED_TRACE(r.config.label);
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_TRUE(std::isfinite(r.frame_ms));
    EXPECT_GT(r.frame_ms, 0.0);
    EXPECT_TRUE(std::isfinite(r.time_ratio));
    EXPECT_TRUE(std::isfinite(r.errors.rmse));
    EXPECT_GT(r.errors.psnr_db, 10.0);  // a head, not noise, against the reference
    // The whole-picture MSE is the mean of the channels': no channel is more than 3x (4.77 dB)
    // worse, and some channel is at least as bad.
    double worst_channel_db = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(r.errors.ssim_channel[c], 0.0) << c;
      EXPECT_LE(r.errors.ssim_channel[c], 1.0) << c;
      EXPECT_GE(r.errors.psnr_channel_db[c], r.errors.psnr_db - 10.0 * std::log10(3.0) - 1e-9);
      worst_channel_db = std::min(worst_channel_db, r.errors.psnr_channel_db[c]);
    }
    EXPECT_LE(worst_channel_db, r.errors.psnr_db + 1e-9);
    EXPECT_EQ(r.errors.pixels, report.head_pixels);
    EXPECT_FALSE(r.passes.empty());
    for (const PassMedian& p : r.passes) EXPECT_TRUE(std::isfinite(p.ms)) << p.pass;
    on_front += r.on_front;
    if (r.config.settings.technique != Technique::kTextureSpace) {  // plain, preintegrated
      EXPECT_EQ(r.light_map_size, 0);
      EXPECT_TRUE(std::isnan(r.copy_ms));
      EXPECT_TRUE(r.fetch_ratios.empty());
    } else {
      EXPECT_GT(r.light_map_size, 0);
      EXPECT_TRUE(std::isfinite(r.copy_ms));
      EXPECT_GT(r.covered_fraction, 0.1);
      EXPECT_LT(r.covered_fraction, 1.0);
      EXPECT_EQ(static_cast<int>(r.fetch_ratios.size()), r.blur_passes);
      for (double f : r.fetch_ratios) EXPECT_TRUE(std::isfinite(f) && f > 0.0);
      if (r.blur_passes > 0) {
        EXPECT_EQ(r.taps_per_pass, r.config.settings.poisson_taps + 1);
      }
    }
  }
  EXPECT_GE(on_front, 1);
  // The fastest row is always on the front (nothing is faster).
  const auto fastest = std::min_element(
      report.rows.begin(), report.rows.end(),
      [](const BenchRow& a, const BenchRow& b) { return a.frame_ms < b.frame_ms; });
  EXPECT_TRUE(fastest->on_front);

  // The outputs carry every row.
  const std::string csv = benchCsv(report);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            report.rows.size() + 1);
  const nlohmann::json json = nlohmann::json::parse(benchJson(report));
  EXPECT_EQ(json["rows"].size(), report.rows.size());
  EXPECT_EQ(json["gl_renderer"], caps().renderer);
  std::ostringstream table;
  printBenchTable(table, report);
  EXPECT_NE(table.str().find("high"), std::string::npos);
}

}  // namespace
}  // namespace skin
