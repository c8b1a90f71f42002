// The command-line tool as a user runs it: images on both platforms, errors with exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "base/image_io.hpp"
#include "platform/gl_context.hpp"
#include "platform/gpio/line_source.hpp"

namespace skin {
namespace {

struct CliRun {
  int exit_code;
  std::string output;
};

CliRun runCli(const std::string& args) {
  const std::string command = std::string(SKINRENDER_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer{};
  while (pipe && fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("skin_cli_" + std::to_string(getpid()) + "_" + name))
      .string();
}

// The upper end of --lightmap's range (src/app/render_command.cpp).
constexpr int kLightMapOptionMax = 16384;

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(Cli, BadOptionValuesExitWith2AndOneLineNamingTheOption) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render --size 0x480", "--size"},
      {"render --size 800", "--size"},
      {"render --blur-passes 99", "--blur-passes"},
      {"render --platform glx", "--platform"},
      {"render --lightmap abc", "--lightmap"},
      {"render --technique pbr", "--technique"},
      {"render --taps 0", "--taps"},
      {"render --frobnicate", "--frobnicate"},
      {"render --frames 0", "--frames"}};
  for (const auto& [args, option] : cases) {
    const CliRun r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_EQ(lines(r.output), 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(option), std::string::npos) << args << "\n" << r.output;
  }
}

// A light map larger than GL_MAX_TEXTURE_SIZE is refused on every driver, the limit queried here
// from the same kind of context: by the context check when twice the limit is inside the CLI's
// range (1..16384), by the range check when it is not (llvmpipe's limit is 16384 itself).
TEST(Cli, LightMapLargerThanTheGpuAllowsIsABadOption) {
  int max_size = 0;
  {
    std::vector<std::string> attempts;
    const std::unique_ptr<GlContext> context =
        createHeadlessContext(PlatformChoice::kEgl, &attempts);
    max_size = detectCapabilities(*context).max_texture_size;
  }
  ASSERT_GT(max_size, 0);
  const int too_big = 2 * max_size;
  const CliRun r = runCli("render --lightmap " + std::to_string(too_big) +
                          " --platform egl --size 8x8 --out " + tempPath("big.png"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  if (too_big <= kLightMapOptionMax) {
    EXPECT_NE(r.output.find("--lightmap " + std::to_string(too_big) +
                            ": larger than this context's GL_MAX_TEXTURE_SIZE " +
                            std::to_string(max_size)),
              std::string::npos)
        << r.output;
  } else {
    EXPECT_NE(r.output.find("--lightmap"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(std::to_string(kLightMapOptionMax)), std::string::npos) << r.output;
  }
  // The option's own range ends at 16384 whatever the driver allows.
  const CliRun over = runCli("render --lightmap " + std::to_string(kLightMapOptionMax + 1) +
                             " --platform egl --size 8x8 --out " + tempPath("big.png"));
  EXPECT_EQ(over.exit_code, 2) << over.output;
  EXPECT_EQ(lines(over.output), 1) << over.output;
  EXPECT_NE(over.output.find("--lightmap"), std::string::npos) << over.output;
  EXPECT_FALSE(std::filesystem::exists(tempPath("big.png")));
}

TEST(Cli, HelpDocumentsEveryOption) {
  const CliRun r = runCli("render --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--platform", "--technique", "--size", "--lightmap", "--blur-passes",
                             "--frames", "--out", "--dump-dir", "--stats-json", "--scene"}) {
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  }
}

std::vector<std::uint8_t> loadPng(const std::string& path, int* w, int* h) {
  DecodedImage image;
  std::string why;
  if (!readPngOrJpegFile(path, 4, &image, &why)) return {};
  *w = image.width;
  *h = image.height;
  return std::move(image.pixels);
}

TEST(Cli, EglAndOsmesaRenderTheDefaultHeadAlike) {
  if (!osmesaAvailable()) GTEST_SKIP() << "this build has no OSMesa platform";
  const std::string common = " --size 240x144 --lightmap 256 --blur-passes 2 ";
  const std::string egl_png = tempPath("egl.png"), osmesa_png = tempPath("osmesa.png");
  const CliRun egl = runCli("render --platform egl" + common + "--out " + egl_png);
  const CliRun osmesa = runCli("render --platform osmesa" + common + "--out " + osmesa_png);
  ASSERT_EQ(egl.exit_code, 0) << egl.output;
  ASSERT_EQ(osmesa.exit_code, 0) << osmesa.output;
  EXPECT_NE(osmesa.output.find("platform osmesa"), std::string::npos) << osmesa.output;
  int w1, h1, w2, h2;
  const auto a = loadPng(egl_png, &w1, &h1);
  const auto b = loadPng(osmesa_png, &w2, &h2);
  ASSERT_EQ(w1, 240);
  ASSERT_EQ(h1, 144);
  ASSERT_EQ(a.size(), b.size());
  double sum = 0;
  int big = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const int d = std::abs(a[i] - b[i]);
    sum += d;
    if (d > 8) ++big;
  }
  EXPECT_LT(sum / a.size(), 0.5);
  EXPECT_LT(big, static_cast<int>(a.size() / 1000));
  std::filesystem::remove(egl_png);
  std::filesystem::remove(osmesa_png);
}

TEST(Cli, StatsJsonNamesRendererFormatAndEveryExecutedPass) {
  const std::string stats = tempPath("stats.json"), png = tempPath("stats.png");
  const CliRun r = runCli("render --size 160x96 --lightmap 128 --blur-passes 3 --frames 3 --out " +
                          png + " --stats-json " + stats);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(stats);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["gl_renderer"].get<std::string>().empty());
  EXPECT_TRUE(j["light_map_format"] == "RGBA16F" || j["light_map_format"] == "RGBA8");
  ASSERT_EQ(j["frames"].size(), 3u);
  std::vector<std::string> names;
  for (const auto& p : j["frames"][0]["passes"]) {
    names.push_back(p["name"]);
    EXPECT_GE(p["ms"].get<double>(), 0.0);
  }
  // The default head has a hair fringe: its translucent shadow pass runs after the opaque one.
  const std::vector<std::string> expected = {"shadow", "hair_shadow", "cull", "irradiance",
                                             "blur",   "blur",        "blur", "final"};
  EXPECT_EQ(names, expected);
  // Per-frame culling and LOD state, and plausible timings: no pass outlasts its frame.
  const auto& frame = j["frames"][2];
  EXPECT_EQ(frame["lod"], "near");
  EXPECT_EQ(frame["lightmap_reused"], false);
  EXPECT_GT(frame["texel_fraction"].get<double>(), 0.0);
  EXPECT_LT(frame["texel_fraction"].get<double>(), 1.0);
  for (const auto& f : j["frames"]) {
    double sum = 0;
    for (const auto& p : f["passes"]) sum += p["ms"].get<double>();
    EXPECT_LE(sum, f["cpu_ms"].get<double>() * 1.5 + 5.0);
  }
  std::filesystem::remove(stats);
  std::filesystem::remove(png);
}

// --orbit-speed is degrees per second in render as in the kiosk: frame n is n / target_fps
// seconds in (generic-mesa 30 fps, jetson-orin-nano 60 fps).
TEST(Cli, OrbitSpeedIsDegreesPerSecondOnTheBoardsFrameClock) {
  for (const auto& [board, step_deg] :
       {std::pair<std::string, double>{"generic-mesa", 1.0}, {"jetson-orin-nano", 0.5}}) {
    const std::string stats = tempPath("orbit_" + board + ".json"),
                      png = tempPath("orbit_" + board + ".png");
    const CliRun r = runCli("render --board " + board +
                            " --platform egl --size 32x32 --lightmap 32 --shadow-map 64 "
                            "--blur-passes 1 --frames 4 --camera-orbit 10 --orbit-speed 30 --out " +
                            png + " --stats-json " + stats);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(stats);
    const nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_EQ(j["frames"].size(), 4u);
    for (int f = 0; f < 4; ++f) {
      EXPECT_NEAR(j["frames"][f]["camera_orbit_deg"].get<double>(), 10.0 + step_deg * f, 1e-9)
          << board << " frame " << f;
    }
    std::filesystem::remove(stats);
    std::filesystem::remove(png);
  }
}

TEST(Cli, DumpDirHoldsEveryStage) {
  const std::string dir = tempPath("dump"), png = tempPath("dump.png");
  const CliRun r = runCli("render --size 160x96 --lightmap 128 --blur-passes 2 --out " + png +
                          " --dump-dir " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"shadow_map.png", "lightmap_0_irradiance.png", "lightmap_1_blur.png",
                           "lightmap_2_blur.png", "lightmap_combined.png", "final.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + name)) << name;
  }
  std::filesystem::remove_all(dir);
  std::filesystem::remove(png);
}

TEST(Cli, UnwritableOutputIsAClearError) {
  const CliRun r = runCli("render --size 16x16 --lightmap 32 --out /nonexistent-dir/x.png");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent-dir/x.png"), std::string::npos) << r.output;
}

// The build links one libgpiod (1.6 or 2.x, or none): gpio-check and --stats-json name the one
// this binary loaded, so a board integrator can tell which switch backend a package carries.
TEST(Cli, GpioCheckAndStatsJsonNameTheGpioBackend) {
  const std::string backend = gpioBackendName();
  const CliRun check = runCli("gpio-check --board generic-mesa");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("gpio backend: " + backend + "\n"), std::string::npos)
      << check.output;
  const std::string stats = tempPath("gpio.json"), png = tempPath("gpio.png");
  const CliRun r = runCli("render --size 64x48 --lightmap 128 --frames 1 --out " + png +
                          " --stats-json " + stats);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(stats);
  EXPECT_EQ(nlohmann::json::parse(in)["gpio_backend"], backend);
  std::filesystem::remove(stats);
  std::filesystem::remove(png);
}

// --msaa N on render, kiosk and bench: only 1, 2, 4, 8, 16; a bad value is one line and exit 2.
TEST(Cli, MsaaTakesOnlySampleCounts) {
  for (const char* command : {"render", "kiosk", "bench"}) {
    for (const char* value : {"3", "32", "0", "four"}) {
      const std::string args = std::string(command) + " --msaa " + value;
      const CliRun r = runCli(args);
      EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
      EXPECT_EQ(lines(r.output), 1) << args << "\n" << r.output;
      EXPECT_NE(r.output.find("--msaa"), std::string::npos) << args << "\n" << r.output;
    }
    const CliRun help = runCli(std::string(command) + " --help");
    EXPECT_NE(help.output.find("--msaa"), std::string::npos) << command;
  }
}

// The stats say how many samples the final pass used: what --msaa asked for, or what the
// context lowered it to, with the warning that says so; and how much of the light map the
// charts and their dilation ring fill.
TEST(Cli, StatsJsonReportsMsaaSamplesAndChartFill) {
  const std::string stats = tempPath("msaa.json"), png = tempPath("msaa.png");
  const CliRun r = runCli("render --size 64x48 --lightmap 128 --blur-passes 1 --msaa 16 --out " +
                          png + " --stats-json " + stats);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(stats);
  const nlohmann::json j = nlohmann::json::parse(in);
  const int samples = j["msaa_samples"].get<int>();
  EXPECT_TRUE(samples == 1 || samples == 2 || samples == 4 || samples == 8 || samples == 16);
  if (samples != 16) {
    EXPECT_NE(r.output.find("warning: --msaa 16 lowered to " + std::to_string(samples) + ": "),
              std::string::npos)
        << r.output;
  }
  EXPECT_NE(r.output.find("final image " + std::to_string(samples) + "x MSAA"), std::string::npos)
      << r.output;
  const double fill = j["chart_fill"].get<double>();
  EXPECT_GT(fill, 0.05);
  EXPECT_LT(fill, 1.0);
  std::filesystem::remove(stats);
  std::filesystem::remove(png);
  // Without a blur there is no stretch map to measure: null, not a made-up number.
  const CliRun plain =
      runCli("render --size 32x32 --technique plain --out " + png + " --stats-json " + stats);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  std::ifstream plain_in(stats);
  EXPECT_TRUE(nlohmann::json::parse(plain_in)["chart_fill"].is_null());
  std::filesystem::remove(stats);
  std::filesystem::remove(png);
}

// A board file whose msaa_samples is no sample count fails like any bad board key.
TEST(Cli, BadBoardMsaaSamplesIsOneLineAndExit2) {
  std::ifstream in(SKIN_SOURCE_DIR "/board_configs/generic-mesa.json");
  nlohmann::ordered_json board = nlohmann::ordered_json::parse(in);
  board["msaa_samples"] = 6;
  const std::string path = tempPath("msaa-board.json");
  std::ofstream(path) << board.dump(2);
  const CliRun r = runCli("render --board " + path + " --size 16x16");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(path + ": msaa_samples: 6 is not a sample count"), std::string::npos)
      << r.output;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace skin
