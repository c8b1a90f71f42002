// The kiosk shows the user's glTF head (issue 16): a board file names the scene, its side-car
// and the asset roots its maps may come from, relative to the board file's folder; --scene and
// --sidecar win over the board; --size sets the headless frames' size. SIGHUP loads the scene
// again when its path or file changed, and a scene that fails to load leaves the old one on
// screen, counted under errors.scene.
//
// The scenes are the built-in head, small, written as .glb with a solid albedo: a green or a
// blue head is something the built-in head (skin-coloured, red above green) cannot render.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "base/image_io.hpp"
#include "gl/objects.hpp"
#include "kiosk/kiosk_loop.hpp"
#include "kiosk/kiosk_signals.hpp"
#include "kiosk/kiosk_stats.hpp"
#include "scene/default_head.hpp"
#include "scene/gltf_writer.hpp"

namespace fs = std::filesystem;

namespace skin {
namespace {

PlatformChoice testPlatform() {
  PlatformChoice choice = PlatformChoice::kEgl;
  if (const char* requested = std::getenv("SKIN_TEST_PLATFORM")) {
    parsePlatformChoice(requested, &choice);
  }
  return choice;
}

// The dominant hue of what is not background (the first pixel's colour): 'g' or 'b' when that
// channel's mean is over 1.5 times each other's, 'r' when red leads, else '?'.
char headHue(const std::vector<std::uint8_t>& rgba) {
  double sum[3] = {0, 0, 0};
  int count = 0;
  for (std::size_t i = 0; i + 3 < rgba.size(); i += 4) {
    bool object = false;
    for (int c = 0; c < 3; ++c) object |= std::abs(int{rgba[i + c]} - int{rgba[c]}) > 6;
    if (!object) continue;
    for (int c = 0; c < 3; ++c) sum[c] += rgba[i + c];
    ++count;
  }
  if (count < 20) return '?';  // no head in the frame
  const double r = sum[0], g = sum[1], b = sum[2];
  if (g > 1.5 * std::max(r, b)) return 'g';
  if (b > 1.5 * std::max(r, g)) return 'b';
  if (r > std::max(g, b)) return 'r';
  return '?';
}

// The built-in head at a size llvmpipe renders in a few ms; with `albedo_srgb` every skin
// texel of its albedo is that colour.
Scene smallHead(std::optional<glm::u8vec3> albedo_srgb) {
  Scene scene = makeDefaultHeadScene({8, 64, 32, false, false});
  if (albedo_srgb) {
    for (SceneObject& object : scene.objects) {
      if (!object.material.base_color) continue;
      Image& image = *object.material.base_color;
      for (std::size_t i = 0; i < image.pixels.size(); i += image.channels) {
        for (int c = 0; c < std::min(image.channels, 3); ++c)
          image.pixels[i + c] = (*albedo_srgb)[c];
      }
    }
  }
  return scene;
}

const glm::u8vec3 kGreen{40, 200, 40};
const glm::u8vec3 kBlue{40, 40, 200};

class KioskSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testPlatform() == PlatformChoice::kOsMesa && !osmesaAvailable()) {
      GTEST_SKIP() << "this build has no OSMesa platform";
    }
    dir_ = fs::temp_directory_path() /
           ("skin-kiosk-scene-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "etc/heads");
    fs::create_directories(dir_ / "etc/maps");
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  // generic-mesa at 96x64 with 64-texel maps and no switch: a frame takes milliseconds.
  nlohmann::json smallBoard() const {
    std::ifstream in(std::string(SKIN_SOURCE_DIR) + "/board_configs/generic-mesa.json");
    nlohmann::json board = nlohmann::json::parse(in);
    board["name"] = "kiosk-scene-test";
    board["output"] = {{"width", 96}, {"height", 64}};
    board["default_preset"] = "low";
    board["presets"]["low"]["light_map_size"] = 64;
    board["presets"]["low"]["shadow_map_size"] = 64;
    board["presets"]["low"]["poisson_taps"] = 4;
    board["msaa_samples"] = 1;
    return board;
  }

  // Written whole and renamed into place, as a deployment tool replaces a file.
  void writeText(const fs::path& path, const std::string& text) {
    std::ofstream(path.string() + ".new", std::ios::binary) << text;
    fs::rename(path.string() + ".new", path);
  }
  void writeBoard(const nlohmann::json& board) { writeText(boardPath(), board.dump(2)); }
  fs::path boardPath() const { return dir_ / "etc/board.json"; }

  // A board naming heads/head.glb, whose side-car takes the albedo from ../maps/green.png: a
  // file outside the model's folder that only the board's asset root lets the loader read.
  nlohmann::json boardWithSidecarMap(bool with_asset_root) {
    writeGlb(smallHead(std::nullopt), (dir_ / "etc/heads/head.glb").string());
    std::vector<std::uint8_t> green;
    for (int i = 0; i < 16; ++i) green.insert(green.end(), {kGreen.r, kGreen.g, kGreen.b});
    writePng((dir_ / "etc/maps/green.png").string(), 4, 4, 3, green);
    writeText(dir_ / "etc/heads/head.sidecar.json",
              R"({"materials": {"*": {"base_color": "../maps/green.png"}}})");
    nlohmann::json board = smallBoard();
    board["scene"] = "heads/head.glb";
    board["sidecar"] = "heads/head.sidecar.json";
    if (with_asset_root) board["asset_roots"] = {"maps"};
    return board;
  }

  KioskOptions smallKiosk(std::int64_t frames) const {
    KioskOptions o;
    o.board = boardPath().string();
    o.platform = testPlatform();
    o.pace = false;
    o.frame_clock = true;
    o.status_every_s = 0.0;
    o.orbit_speed_deg_s = 0.0;
    o.frames = frames;
    o.head = {8, 64, 32, false, false};
    return o;
  }

  fs::path dir_;
};

// Hooks recording the log and each frame's hue; SIGHUP reaches the loop through the real
// handlers (raise() runs the handler before it returns, so the reload frame is known).
struct HueRun {
  KioskHooks hooks;
  std::vector<std::string> lines;
  std::string hues;  // one letter a frame
  HueRun() {
    hooks.log = [this](const std::string& line) { lines.push_back(line); };
    hooks.stop = &kioskSignals().stop;
    hooks.reload = &kioskSignals().reload;
    hooks.on_frame = [this](std::int64_t, const Renderer& r, const FrameStats&) {
      hues += headHue(r.finalImageRgba8());
    };
  }
  HueRun(const HueRun&) = delete;
  HueRun& operator=(const HueRun&) = delete;

  std::vector<std::string> containing(const std::string& text) const {
    std::vector<std::string> found;
    for (const auto& l : lines) {
      if (l.find(text) != std::string::npos) found.push_back(l);
    }
    return found;
  }
};

nlohmann::json readJsonFile(const fs::path& path) {
  std::ifstream in(path.string());
  return nlohmann::json::parse(in);
}

TEST(HeadHue, TheBuiltInHeadIsRedAboveGreen) {
  // What the tests below tell scenes apart by, checked on the albedo alone: the built-in
  // head's skin is red-led, never 'g' or 'b'.
  const Scene head = smallHead(std::nullopt);
  const Image& albedo = *head.objects[0].material.base_color;
  std::vector<std::uint8_t> rgba = {0, 0, 0, 255};  // a background pixel first
  for (int y = 0; y < albedo.height; ++y) {
    for (int x = 0; x < albedo.width; ++x) {
      rgba.insert(rgba.end(), {albedo.at(x, y, 0), albedo.at(x, y, 1), albedo.at(x, y, 2), 255});
    }
  }
  EXPECT_EQ(headHue(rgba), 'r');
}

TEST_F(KioskSceneTest, BoardFileNamesTheSceneItsSidecarAndAssetRootsBesideIt) {
  writeBoard(boardWithSidecarMap(/*with_asset_root=*/true));
  KioskOptions o = smallKiosk(3);
  o.stats_json = (dir_ / "stats.json").string();
  // Started from another folder, as the systemd unit starts it from /.
  const fs::path before = fs::current_path();
  fs::current_path("/");
  HueRun run;
  KioskReport report;
  const int code = runKioskLoop(o, run.hooks, &report);
  fs::current_path(before);
  ASSERT_EQ(code, 0) << (run.lines.empty() ? "" : run.lines.back());
  EXPECT_EQ(run.hues, "ggg");  // the side-car's map from the asset root, not the file's albedo
  EXPECT_EQ(run.containing("scene " + (dir_ / "etc/heads/head.glb").string()).size(), 1u);
  const nlohmann::json stats = readJsonFile(dir_ / "stats.json");
  EXPECT_EQ(stats["scene"], (dir_ / "etc/heads/head.glb").string());
  EXPECT_EQ(stats["errors"]["scene"], 0);
}

TEST_F(KioskSceneTest, WithoutTheAssetRootTheSidecarsMapIsRefusedBeforeAnyContext) {
  writeBoard(boardWithSidecarMap(/*with_asset_root=*/false));
  const int objects_before = liveGlObjects();
  HueRun run;
  KioskReport report;
  EXPECT_EQ(runKioskLoop(smallKiosk(3), run.hooks, &report), 2);
  ASSERT_EQ(run.lines.size(), 1u);  // one line, and no "kiosk on <platform>": no context opened
  EXPECT_NE(run.lines[0].find("green.png"), std::string::npos) << run.lines[0];
  EXPECT_NE(run.lines[0].find("outside"), std::string::npos) << run.lines[0];
  EXPECT_EQ(report.frames, 0);
  EXPECT_EQ(liveGlObjects(), objects_before);
}

TEST_F(KioskSceneTest, AnAssetRootThatIsNoFolderIsNamed) {
  nlohmann::json board = boardWithSidecarMap(true);
  board["asset_roots"] = {"no-such-folder"};
  writeBoard(board);
  HueRun run;
  KioskReport report;
  EXPECT_EQ(runKioskLoop(smallKiosk(1), run.hooks, &report), 2);
  ASSERT_EQ(run.lines.size(), 1u);
  EXPECT_EQ(run.lines[0], "skinrender: " + boardPath().string() + ": asset_roots: '" +
                              (dir_ / "etc/no-such-folder").string() + "' is not a folder");
}

TEST_F(KioskSceneTest, CommandLineSceneWinsOverTheBoards) {
  writeBoard(boardWithSidecarMap(true));  // green through the board's side-car
  writeGlb(smallHead(kBlue), (dir_ / "blue.glb").string());
  KioskOptions o = smallKiosk(2);
  o.scene_path = (dir_ / "blue.glb").string();  // and not the board's side-car with it
  HueRun run;
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, run.hooks, &report), 0) << run.lines.back();
  EXPECT_EQ(run.hues, "bb");
}

TEST_F(KioskSceneTest, CommandLineSidecarWinsOverTheBoardsForTheBoardsScene) {
  writeBoard(boardWithSidecarMap(true));
  writeText(dir_ / "etc/heads/plain.sidecar.json", R"({"meshes": {"*": {"role": "skin"}}})");
  KioskOptions o = smallKiosk(1);
  o.sidecar = (dir_ / "etc/heads/plain.sidecar.json").string();  // no green map
  HueRun run;
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, run.hooks, &report), 0) << run.lines.back();
  EXPECT_EQ(run.hues, "r");  // the file's own skin albedo
}

TEST_F(KioskSceneTest, SidecarWithoutAnySceneIsOneLineAndExitCodeTwo) {
  writeBoard(smallBoard());
  KioskOptions o = smallKiosk(1);
  o.sidecar = (dir_ / "x.skin.json").string();
  HueRun run;
  KioskReport report;
  EXPECT_EQ(runKioskLoop(o, run.hooks, &report), 2);
  ASSERT_EQ(run.lines.size(), 1u);
  EXPECT_NE(run.lines[0].find("needs --scene or a board file that names a scene"),
            std::string::npos)
      << run.lines[0];
}

TEST_F(KioskSceneTest, SizeGivesHeadlessFramesOfThatSize) {
  writeBoard(smallBoard());
  KioskOptions o = smallKiosk(1);
  o.size = ImageSize{320, 240};
  o.dump_every = 1;
  o.dump_dir = (dir_ / "dump").string();
  HueRun run;
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, run.hooks, &report), 0) << run.lines.back();
  DecodedImage dump;
  std::string why;
  ASSERT_TRUE(readPngOrJpegFile((dir_ / "dump/frame-00000000.png").string(), 4, &dump, &why))
      << why;
  EXPECT_EQ(dump.width, 320);
  EXPECT_EQ(dump.height, 240);
  EXPECT_EQ(run.containing(", 320x240, ").size(), 1u);
}

TEST_F(KioskSceneTest, SizeWithKmsIsRefusedBeforeAnyDisplay) {
  writeBoard(smallBoard());
  KioskOptions o = smallKiosk(1);
  o.output = "kms";
  o.size = ImageSize{320, 240};
  HueRun run;
  KioskReport report;
  EXPECT_EQ(runKioskLoop(o, run.hooks, &report), 2);
  ASSERT_EQ(run.lines.size(), 1u);
  EXPECT_EQ(run.lines[0],
            "skinrender: --size: with --output kms the frames are the display mode's size "
            "(choose it as kms:CONNECTOR@WxH)");
}

// Frame 3: SIGHUP with nothing changed (the board is re-read, the scene is not). Frame 5: the
// scene replaced by a broken file: the old scene stays, one warning, errors.scene 1. Frame 9:
// a valid blue head written over the same file in place (same inode, new mtime): it is loaded.
TEST_F(KioskSceneTest, SighupLoadsAChangedSceneAndKeepsTheOldOneWhenTheNewOneIsBroken) {
  nlohmann::json board = smallBoard();
  board["scene"] = "heads/head.glb";
  writeBoard(board);
  const fs::path scene = dir_ / "etc/heads/head.glb";
  writeGlb(smallHead(kGreen), scene.string());
  KioskOptions o = smallKiosk(14);
  o.stats_json = (dir_ / "stats.json").string();
  const int objects_before = liveGlObjects();
  KioskSignalHandlers handlers;
  HueRun run;
  std::size_t warnings_after_broken = 0;
  run.hooks.before_frame = [&](std::int64_t f) {
    if (f == 3) raise(SIGHUP);
    if (f == 5) {
      writeText(scene, "glTF but not really");
      raise(SIGHUP);
    }
    if (f == 8) warnings_after_broken = run.containing("warning:").size();
    if (f == 9) {
      writeGlb(smallHead(kBlue), scene.string());
      raise(SIGHUP);
    }
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, run.hooks, &report), 0) << run.lines.back();
  // The reload happens at the frame after the signal.
  EXPECT_EQ(run.hues,
            "gggggggggg"
            "bbbb");
  EXPECT_EQ(report.reloads, 3);  // the board, every time
  EXPECT_EQ(report.scene_reloads, 1);
  EXPECT_EQ(report.errors[static_cast<int>(KioskErrorKind::kScene)], 1);
  EXPECT_EQ(report.recoveries, 0);
  EXPECT_EQ(warnings_after_broken, 1u);
  const auto warnings = run.containing("warning:");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("SIGHUP: scene " + scene.string() + ": " + scene.string()),
            std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("keeping the scene in use"), std::string::npos) << warnings[0];
  EXPECT_EQ(run.containing("frame 10: SIGHUP: scene " + scene.string() + " loaded").size(), 1u);
  const nlohmann::json stats = readJsonFile(dir_ / "stats.json");
  EXPECT_EQ(stats["errors"]["scene"], 1);
  EXPECT_EQ(stats["scene_reloads"], 1);
  EXPECT_EQ(liveGlObjects(), objects_before);
}

// A board re-read on SIGHUP that names another scene: the new one from the next frame.
TEST_F(KioskSceneTest, SighupWithABoardNamingAnotherSceneSwitchesToIt) {
  writeGlb(smallHead(kGreen), (dir_ / "etc/heads/green.glb").string());
  writeGlb(smallHead(kBlue), (dir_ / "etc/heads/blue.glb").string());
  nlohmann::json board = smallBoard();
  board["scene"] = "heads/green.glb";
  writeBoard(board);
  KioskSignalHandlers handlers;
  HueRun run;
  run.hooks.before_frame = [&](std::int64_t f) {
    if (f == 2) {
      board["scene"] = "heads/blue.glb";
      writeBoard(board);
      raise(SIGHUP);
    }
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(smallKiosk(5), run.hooks, &report), 0) << run.lines.back();
  EXPECT_EQ(run.hues, "gggbb");
  EXPECT_EQ(report.scene_reloads, 1);
  EXPECT_TRUE(run.containing("warning:").empty());
}

// Only the side-car changed (its map now green): that is a changed scene too.
TEST_F(KioskSceneTest, SighupAfterTheSidecarChangedLoadsTheSceneAgain) {
  nlohmann::json board = boardWithSidecarMap(true);
  const fs::path sidecar = dir_ / "etc/heads/head.sidecar.json";
  writeText(sidecar, R"({"meshes": {"*": {"role": "skin"}}})");
  writeBoard(board);
  KioskSignalHandlers handlers;
  HueRun run;
  run.hooks.before_frame = [&](std::int64_t f) {
    if (f == 1) {
      writeText(sidecar, R"({"materials": {"*": {"base_color": "../maps/green.png"}}})");
      raise(SIGHUP);
    }
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(smallKiosk(4), run.hooks, &report), 0) << run.lines.back();
  EXPECT_EQ(run.hues, "rrgg");
  EXPECT_EQ(report.scene_reloads, 1);
}

}  // namespace
}  // namespace skin
