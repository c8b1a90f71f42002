// A bench run as people and tools read it, from a report made by hand (no context): the
// scattering measures reach the table, one CSV column per channel and [r, g, b] in JSON, a
// missing measure is "-" in text and null in JSON, and scripts/plot_bench.py draws the JSON
// with matplotlib as PNG and SVG.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>

#include "bench/bench_report.hpp"

namespace skin {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

BenchRow row(const std::string& label, double frame_ms, double psnr_db, double scatter_red) {
  BenchRow r;
  r.config.label = label;
  r.config.axis = "preset";
  r.light_map_size = 512;
  r.light_map_format = "rgba16f";
  r.blur_passes = 3;
  r.taps_per_pass = 13;
  r.frame_ms = frame_ms;
  r.errors.psnr_db = psnr_db;
  r.errors.psnr_channel_db = {psnr_db - 2.0, psnr_db + 1.0, psnr_db + 1.5};
  r.errors.ssim_channel = {0.91, 0.97, 0.98};
  r.errors.ssim = (0.91 + 0.97 + 0.98) / 3.0;
  r.errors.pixels = 1000;
  r.scatter_error = {scatter_red, 0.5, kNaN};  // blue: no scattering to measure
  r.scatter_denominator = {0.0123, 0.0021, 0.0};
  r.scatter_error_mean = scatter_red * 0.9;
  r.blur_error = {0.021, 0.034, 0.05};
  r.copy_ms = 0.5;
  r.fetch_ratios = {1.0, 1.1, 1.2};
  return r;
}

BenchReport report() {
  BenchReport rep;
  rep.board = "generic-mesa";
  rep.anchor = "high";
  rep.gl_renderer = "llvmpipe (LLVM 15.0.6, 256 bits)";
  rep.width = 200;
  rep.height = 120;
  rep.rows = {row("plain", 2.0, 38.1, 1.0),     row("low", 4.0, 39.5, 0.4),
              row("medium", 6.0, 40.7, 0.22),   row("high", 9.0, 40.9, 0.14),
              row("taps 32", 12.0, 40.8, 0.16), row("preintegrated radial", 2.5, 38.2, 0.99)};
  rep.rows[0].light_map_size = 0;
  rep.rows[0].blur_error = noChannelValues();  // plain has no light map
  rep.rows[3].edge_error = {1.5, 2.5, 3.5};
  rep.rows[3].edge_width_mm = {2.9, 0.9, 0.5};
  rep.edge_width_model_mm = {3.0, 1.0, 0.55};
  rep.reference_edge_error = {0.2, 0.3, 0.4};
  rep.anchor_row = 3;
  return rep;
}

TEST(BenchReport, TheTableShowsRedScatteringBlurAndEdgeAndDashesForMissing) {
  std::ostringstream out;
  printBenchTable(out, report());
  const std::string table = out.str();
  for (const char* header : {"scat_r", "scat_den", "blur%_r", "edge%_r", "PSNR_dB"}) {
    EXPECT_NE(table.find(header), std::string::npos) << header;
  }
  // high's row: red scatter error 0.140, its denominator, blur 2.10%, edge 1.50%.
  std::istringstream lines(table);
  std::string line, high;
  while (std::getline(lines, line)) {
    if (line.rfind("high ", 0) == 0) high = line;
  }
  ASSERT_FALSE(high.empty()) << table;
  EXPECT_NE(high.find(" 0.140 "), std::string::npos) << high;
  EXPECT_NE(high.find(" 0.01230 "), std::string::npos) << high;
  EXPECT_NE(high.find(" 2.10 "), std::string::npos) << high;
  EXPECT_NE(high.find(" 1.50 "), std::string::npos) << high;
  EXPECT_LE(high.size(), 140u) << "the table stays readable";
  // Columns line up whatever the labels' length: PSNR starts at the same offset on every line.
  std::istringstream aligned(table);
  std::getline(aligned, line);
  const std::size_t psnr_end = line.find("PSNR_dB") + std::string("PSNR_dB").size();
  const std::vector<std::string> psnr = {"38.10", "39.50", "40.70", "40.90", "40.80", "38.20"};
  for (const std::string& expected : psnr) {
    std::getline(aligned, line);
    EXPECT_EQ(line.substr(psnr_end - expected.size(), expected.size()), expected) << line;
  }
  // plain has no blur error and no edge error: dashes.
  std::istringstream again(table);
  while (std::getline(again, line)) {
    if (line.rfind("plain ", 0) == 0) {
      EXPECT_NE(line.find(" - "), std::string::npos) << line;
    }
  }
}

TEST(BenchReport, CsvHasOneColumnPerChannel) {
  const std::string csv = benchCsv(report());
  const std::string header = csv.substr(0, csv.find('\n'));
  std::vector<std::string> columns;
  std::stringstream cells(header);
  for (std::string c; std::getline(cells, c, ',');) columns.push_back(c);
  for (const char* name :
       {"scatter_error", "scatter_denominator", "blur_error", "edge_error", "edge_error_texture",
        "edge_width_mm", "edge_width_texture_mm", "ssim"}) {
    for (const char* channel : {"_r", "_g", "_b"}) {
      const std::string column = std::string(name) + channel;
      EXPECT_NE(std::find(columns.begin(), columns.end(), column), columns.end()) << column;
    }
  }
  for (const char* column :
       {"psnr_db", "psnr_r_db", "psnr_g_db", "psnr_b_db", "scatter_error_mean"})
    EXPECT_NE(std::find(columns.begin(), columns.end(), column), columns.end()) << column;
  // Every row has as many cells as the header (no quoted commas in these labels or errors).
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','),
              std::count(header.begin(), header.end(), ','))
        << line;
  }
  EXPECT_EQ(rows, 6);
  // high's red scatter error and blue's missing one, by column.
  const auto column = [&](const std::string& name) {
    return std::find(columns.begin(), columns.end(), name) - columns.begin();
  };
  std::istringstream again(csv);
  std::getline(again, line);
  for (int i = 0; i < 4; ++i) std::getline(again, line);  // plain, low, medium, high
  std::vector<std::string> high;
  std::stringstream high_cells(line);
  for (std::string c; std::getline(high_cells, c, ',');) high.push_back(c);
  EXPECT_EQ(high[column("scatter_error_r")], "0.140000");
  EXPECT_EQ(high[column("scatter_error_b")], "-");
  EXPECT_EQ(high[column("edge_width_mm_g")], "0.900000");
}

TEST(BenchReport, JsonCarriesEachMeasureAsRgbWithNullForMissing) {
  const nlohmann::json j = nlohmann::json::parse(benchJson(report()));
  const nlohmann::json& high = j["rows"][3];
  EXPECT_EQ(high["config"], "high");
  EXPECT_DOUBLE_EQ(high["scatter_error"][0].get<double>(), 0.14);
  EXPECT_DOUBLE_EQ(high["scatter_error"][1].get<double>(), 0.5);
  EXPECT_TRUE(high["scatter_error"][2].is_null());
  EXPECT_DOUBLE_EQ(high["scatter_denominator"][0].get<double>(), 0.0123);
  EXPECT_NEAR(high["scatter_error_mean"].get<double>(), 0.126, 1e-12);
  EXPECT_DOUBLE_EQ(high["blur_error"][2].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(high["edge_error"][1].get<double>(), 2.5);
  EXPECT_TRUE(high["edge_error_texture"][0].is_null());
  EXPECT_DOUBLE_EQ(high["edge_width_mm"][0].get<double>(), 2.9);
  EXPECT_TRUE(high["edge_width_texture_mm"][1].is_null());
  EXPECT_DOUBLE_EQ(high["psnr_db"].get<double>(), 40.9);
  EXPECT_DOUBLE_EQ(high["psnr_channel_db"][0].get<double>(), 38.9);
  EXPECT_DOUBLE_EQ(high["ssim"][0].get<double>(), 0.91);
  EXPECT_NEAR(high["ssim_mean"].get<double>(), (0.91 + 0.97 + 0.98) / 3.0, 1e-12);
  EXPECT_TRUE(j["rows"][0]["blur_error"][0].is_null());
  EXPECT_DOUBLE_EQ(j["edge_width_model_mm"][2].get<double>(), 0.55);
  EXPECT_DOUBLE_EQ(j["reference_edge_error"][0].get<double>(), 0.2);
  for (const nlohmann::json& r : j["rows"]) {
    for (const char* name :
         {"scatter_error", "scatter_denominator", "blur_error", "edge_error", "edge_error_texture",
          "edge_width_mm", "edge_width_texture_mm", "psnr_channel_db", "ssim"}) {
      EXPECT_EQ(r[name].size(), 3u) << name;
    }
  }
}

TEST(BenchReport, TheSummaryQuotesTheEdgeModelAndTheReferencesError) {
  std::ostringstream out;
  printBenchSummary(out, report());
  EXPECT_NE(out.str().find("width r/g/b 3.000/1.000/0.550 mm"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("0.20/0.30/0.40% of the step"), std::string::npos) << out.str();
}

// --- The picture: scripts/plot_bench.py ------------------------------------------------------

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(BenchPlot, TheScriptDrawsPngAndSvgFromTheJson) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (scripts/install_deps.sh installs "
                    "python3-matplotlib): the plot script cannot run here";
  }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("skin-bench-plot-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path json = dir / "bench.json";
  std::ofstream(json) << benchJson(report());
  const std::filesystem::path png = dir / "trade.png";
  const std::string command = std::string("/usr/bin/python3 ") + SKIN_SOURCE_DIR +
                              "/scripts/plot_bench.py " + json.string() + " " + png.string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string png_bytes = readFile(png);
  ASSERT_GE(png_bytes.size(), 8u);
  EXPECT_EQ(png_bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(png_bytes.size(), 10000u) << "two panels with points, not an empty canvas";
  const std::string svg = readFile(dir / "trade.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // Labels are drawn as text in the SVG (matplotlib writes glyphs as paths, with the text kept
  // in comments), so every row's label is there.
  for (const char* label : {"plain", "medium", "taps 32"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
  // A bad JSON is one line and exit code 2, not a traceback.
  std::ofstream(dir / "bad.json") << "{not json";
  const std::string bad = std::string("/usr/bin/python3 ") + SKIN_SOURCE_DIR +
                          "/scripts/plot_bench.py " + (dir / "bad.json").string() + " " +
                          (dir / "bad.png").string() + " 2>/dev/null";
  const int status = std::system(bad.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace skin
