// `skinrender kiosk` as a user and the systemd unit start it, run as a child process: a bad
// scene is one line and exit code 2 before any GL context opens, a board file naming a scene
// works from the unit's command line, and issue 16's command shows the scanned head of
// ../shared/assets (in CI that test must run: tests/check_skips.py fails a skip there).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/image_io.hpp"
#include "scene/default_head.hpp"
#include "scene/gltf_writer.hpp"
#include "skinrender_child.hpp"

namespace fs = std::filesystem;

namespace skin {
namespace {

using test::ChildRun;
using test::runSkinrender;

int lineCount(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

DecodedImage readImage(const fs::path& path) {
  DecodedImage image;
  std::string why;
  if (!readPngOrJpegFile(path.string(), 4, &image, &why)) ADD_FAILURE() << why;
  return image;
}

// Pixels that differ from the first (the background) by more than 6 in a channel.
std::vector<bool> objectMask(const DecodedImage& image) {
  std::vector<bool> mask(static_cast<std::size_t>(image.width) * image.height);
  const std::vector<std::uint8_t>& p = image.pixels;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(int{p[4 * i + c]} - int{p[c]}) > 6) mask[i] = true;
    }
  }
  return mask;
}

// Intersection over union of two silhouettes of the same size.
double silhouetteOverlap(const std::vector<bool>& a, const std::vector<bool>& b) {
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    both += a[i] && b[i];
    either += a[i] || b[i];
  }
  return either ? static_cast<double>(both) / static_cast<double>(either) : 0.0;
}

class KioskCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skin-kiosk-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(KioskCli, BadSceneIsOneLineAndExitCodeTwoBeforeAnyContext) {
  const ChildRun r =
      runSkinrender({"kiosk", "--scene", path("missing.glb"), "--frames", "1"}, 20.0);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(path("missing.glb")), std::string::npos) << r.output;
  // The context's line ("kiosk on <platform> ..., GL_RENDERER ...") never came.
  EXPECT_EQ(r.output.find("GL_RENDERER"), std::string::npos) << r.output;
}

TEST_F(KioskCli, SizeWithKmsIsOneLineAndExitCodeTwo) {
  const ChildRun r = runSkinrender(
      {"kiosk", "--output", "kms", "--size", "320x240", "--frames", "1", "--display-timeout", "0"},
      20.0);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("--size: with --output kms"), std::string::npos) << r.output;
}

// skinrender-kiosk.service's ExecStart with the board file of board_configs/README.md (the
// headless output instead of kms, and a frame limit): the dumps show the board's scene.
TEST_F(KioskCli, BoardFileNamingASceneWorksFromTheUnitsCommandLine) {
  fs::create_directories(dir_ / "heads");
  Scene head = makeDefaultHeadScene({8, 64, 32, false, false});
  for (SceneObject& object : head.objects) {
    if (!object.material.base_color) continue;
    Image& albedo = *object.material.base_color;
    for (std::size_t i = 0; i < albedo.pixels.size(); i += albedo.channels) {
      albedo.pixels[i] = 40;  // a green head: the built-in one is red-led
      if (albedo.channels > 1) albedo.pixels[i + 1] = 200;
      if (albedo.channels > 2) albedo.pixels[i + 2] = 40;
    }
  }
  writeGlb(head, path("heads/visitor.glb"));
  std::ifstream in(std::string(SKIN_SOURCE_DIR) + "/board_configs/generic-mesa.json");
  nlohmann::json board = nlohmann::json::parse(in);
  board["name"] = "museum";
  board["output"] = {{"width", 160}, {"height", 120}};
  board["msaa_samples"] = 1;
  board["scene"] = "heads/visitor.glb";
  std::ofstream(path("board.json")) << board.dump(2);
  const ChildRun r =
      runSkinrender({"kiosk", "--board", path("board.json"), "--output", "headless",
                     "--status-every", "10", "--stats-json", path("stats.json"), "--quality", "low",
                     "--frames", "2", "--dump-every", "1", path("dump"), "--no-pacing"},
                    60.0);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const DecodedImage frame = readImage(dir_ / "dump/frame-00000001.png");
  ASSERT_EQ(frame.width, 160);
  ASSERT_EQ(frame.height, 120);
  double sum[3] = {0, 0, 0};
  const std::vector<bool> mask = objectMask(frame);
  for (std::size_t i = 0; i < mask.size(); ++i) {
    for (int c = 0; c < 3; ++c) sum[c] += mask[i] ? frame.pixels[4 * i + c] : 0;
  }
  EXPECT_GT(sum[1], 1.5 * std::max(sum[0], sum[2])) << "the dump is not the board's green head";
  std::ifstream stats_in(path("stats.json"));
  const nlohmann::json stats = nlohmann::json::parse(stats_in);
  EXPECT_EQ(stats["scene"], path("heads/visitor.glb"));
}

// Issue 16's "done when": the scan with its maps from ../shared/assets, 30 frames at 640x480,
// a dump every 10, at generic-mesa's low preset single-sampled. The issue's command as written
// (the medium preset, 4x MSAA) took 22 to 33 s on llvmpipe on this busy 2-core machine, about
// 670 ms a frame; low without MSAA takes about 10 s.
TEST_F(KioskCli, ScannedHeadFromTheIssueDumpsThreeFramesOfIt) {
  const std::string assets = SKIN_SHARED_ASSETS;
  if (::access((assets + "/README.md").c_str(), R_OK) != 0) {
    GTEST_SKIP() << assets << " is absent: the third-party glTF files live outside the repo";
  }
  const std::string scan = assets + "/LeePerrySmith";
  // The maps are beside the scan, outside the side-car's folder: --asset-root lets them in.
  std::ofstream(path("lps.skin.json")) << R"({"materials": {"Material.002": {
      "base_color": ")" << scan << R"(/Map-COL.jpg",
      "normal": ")" << scan << R"(/Infinite-Level_02_Tangent_SmoothUV.jpg",
      "specular": ")" << scan << R"(/Map-SPEC.jpg", "flip_y": true}}})";
  const std::vector<std::string> scene = {"--scene",      scan + "/LeePerrySmith.glb",
                                          "--sidecar",    path("lps.skin.json"),
                                          "--asset-root", scan};
  std::vector<std::string> kiosk = {"kiosk"};
  kiosk.insert(kiosk.end(), scene.begin(), scene.end());
  for (const char* a : {"--size", "640x480", "--frames", "30", "--dump-every", "10"}) {
    kiosk.push_back(a);
  }
  kiosk.push_back(path("dump"));
  for (const char* a : {"--quality", "low", "--msaa", "1"}) kiosk.push_back(a);
  const ChildRun r = runSkinrender(kiosk, 300.0);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> dumps;
  for (const auto& entry : fs::directory_iterator(dir_ / "dump")) {
    dumps.push_back(entry.path().filename().string());
  }
  std::sort(dumps.begin(), dumps.end());
  EXPECT_EQ(dumps, (std::vector<std::string>{"frame-00000000.png", "frame-00000010.png",
                                             "frame-00000020.png"}));
  // That head: frame 0 (the orbit has barely begun) has the silhouette `render` gives the same
  // scene at the same size.
  std::vector<std::string> render = {"render"};
  render.insert(render.end(), scene.begin(), scene.end());
  for (const char* a : {"--size", "640x480", "--quality", "low", "--msaa", "1", "--out"}) {
    render.push_back(a);
  }
  render.push_back(path("render.png"));
  const ChildRun rendered = runSkinrender(render, 120.0);
  ASSERT_EQ(rendered.exit_code, 0) << rendered.output;
  const DecodedImage kiosk_frame = readImage(dir_ / "dump/frame-00000000.png");
  const DecodedImage render_frame = readImage(dir_ / "render.png");
  ASSERT_EQ(kiosk_frame.width, 640);
  ASSERT_EQ(kiosk_frame.height, 480);
  ASSERT_EQ(render_frame.width, 640);
  const std::vector<bool> kiosk_mask = objectMask(kiosk_frame);
  const double head_share =
      static_cast<double>(std::count(kiosk_mask.begin(), kiosk_mask.end(), true)) /
      static_cast<double>(kiosk_mask.size());
  EXPECT_GT(head_share, 0.05);
  EXPECT_LT(head_share, 0.9);
  EXPECT_GT(silhouetteOverlap(kiosk_mask, objectMask(render_frame)), 0.95);
  RecordProperty("kiosk_wall_s", std::to_string(r.wall_s));
}

}  // namespace
}  // namespace skin
