// Board configs through the renderer on the live context: every shipped board renders
// every preset it ships; switching presets every few frames, through the quality switch's own
// debounce path, releases every GL object and keeps resident memory flat; and a board whose
// switch cannot be opened (no GPIO chip here) warns once, keeps its default preset and renders.
#include <gtest/gtest.h>

#include "sanitizer.hpp"

#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "config/board_catalog.hpp"
#include "config/board_config.hpp"
#include "control/quality_switch.hpp"
#include "gl/objects.hpp"
#include "gl_test_env.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"
#include "setup/bad_option.hpp"
#include "setup/quality_selection.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {
namespace {

// Small output: these tests are about the presets' light-map work, not the final raster.
constexpr int kWidth = 160;
constexpr int kHeight = 96;
constexpr int kTestLightMapBudget = 2048;

// Board, then preset, as every command resolves them; only the output size is the test's own.
RenderSettings settingsFor(const BoardConfig& board, const QualityPreset& preset) {
  SettingsOverrides overrides;
  overrides.size = ImageSize{kWidth, kHeight};
  return resolveRenderSettings(board, preset.name, overrides);
}

// Pixels that differ from the top-left corner (background: the head is framed in the middle).
int headPixels(const std::vector<std::uint8_t>& rgba) {
  int count = 0;
  for (std::size_t i = 0; i + 3 < rgba.size(); i += 4) {
    int diff = 0;
    for (int c = 0; c < 3; ++c) diff += std::abs(int(rgba[i + c]) - int(rgba[c]));
    if (diff > 12) ++count;
  }
  return count;
}

int nonFinite(const std::vector<float>& values) {
  int count = 0;
  for (float v : values) count += !std::isfinite(v);
  return count;
}

// Resident set size. With `trim`, glibc first hands its free heap pages back, so the number is
// memory in use rather than what the allocator happens to keep.
double residentMiB(bool trim = false) {
#ifdef __GLIBC__
  if (trim) malloc_trim(0);
#else
  (void)trim;
#endif
  std::ifstream statm("/proc/self/statm");
  long size_pages = 0, resident_pages = 0;
  statm >> size_pages >> resident_pages;
  return double(resident_pages) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool machineHasGpioChips() {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
    if (entry.path().filename().string().rfind("gpiochip", 0) == 0) return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// 1. Every shipped board x every preset, fitted to this context, renders one sound frame.

// The shipped boards' names; empty when one fails to parse (test_board_config reports which,
// and ShippedBoards.Parse fails here).
std::vector<std::string> shippedBoardNamesOrNone() {
  try {
    std::vector<std::string> names;
    for (const BoardConfig& board : shippedBoards()) names.push_back(board.name);
    return names;
  } catch (const ConfigError&) {
    return {};
  }
}

std::string caseName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

TEST(ShippedBoards, Parse) {
  EXPECT_NO_THROW(shippedBoards());
  EXPECT_EQ(shippedBoardNamesOrNone().size(), 6u);
}

// One case per board, its presets in a loop: one context and one scene serve them all.
class ShippedBoardTest : public test::GlTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(ShippedBoardTest, EveryPresetRendersOneFrameOnThisContext) {
  BoardConfig board = resolveBoardConfig(GetParam());
  for (const std::string& w : fitBoardToContext(&board, caps())) {
    std::printf("fit: %s\n", w.c_str());
  }
  ASSERT_GE(board.presets.size(), 3u);
  const Scene scene = makeDefaultHeadScene();
  for (const QualityPreset& preset : board.presets) {
    SCOPED_TRACE(board.name + " preset " + preset.name);
    ASSERT_LE(preset.light_map_size, caps().max_texture_size);
    ASSERT_LE(preset.shadow_map_size, caps().max_texture_size);

    // Light maps above kTestLightMapBudget are rendered at that size (blur passes, taps and
    // shadow map as the preset says) unless SKIN_TEST_FULL_PRESETS=1: on llvmpipe one frame of
    // an 8192 light map takes about a minute on two cores, 4096 about ten seconds.
    RenderSettings settings = settingsFor(board, preset);
    if (!std::getenv("SKIN_TEST_FULL_PRESETS") && settings.light_map_size > kTestLightMapBudget) {
      std::printf(
          "%s/%s: light map %d rendered at %d to keep the test fast "
          "(SKIN_TEST_FULL_PRESETS=1 renders it whole)\n",
          board.name.c_str(), preset.name.c_str(), settings.light_map_size, kTestLightMapBudget);
      settings.light_map_size = kTestLightMapBudget;
    }
    const int live_before = liveGlObjects();
    {
      Renderer renderer(caps(), scene, settings);
      const FrameStats stats = renderer.renderFrame();
      const FramePlan& plan = renderer.plan();
      EXPECT_EQ(stats.lod, LodLevel::kNear) << "the default camera is near: the whole preset runs";
      EXPECT_EQ(plan.light_map_size, settings.light_map_size);
      EXPECT_EQ(plan.shadow_map_size, preset.shadow_map_size);
      EXPECT_EQ(plan.count(PassKind::kBlur), preset.blur_passes) << plan.describe();
      EXPECT_EQ(plan.has(PassKind::kHairShadow), preset.hair_shadows) << plan.describe();

      const std::vector<float> light_map = renderer.lightMapLinear();
      ASSERT_EQ(light_map.size(), std::size_t(plan.light_map_size) * plan.light_map_size * 4);
      EXPECT_EQ(nonFinite(light_map), 0) << "NaN/Inf texels in the light map";

      const int head = headPixels(renderer.finalImageRgba8());
      EXPECT_GT(head, kWidth * kHeight / 10) << "the image is (nearly) all background";
      std::printf(
          "%s/%s: light map %d (%s), %d blur passes, %d taps, shadow %d, %d head "
          "pixels, %.1f ms CPU, %zu render-target bytes\n",
          board.name.c_str(), preset.name.c_str(), plan.light_map_size,
          renderer.lightMapFormat().name, plan.count(PassKind::kBlur), preset.poisson_taps,
          plan.shadow_map_size, head, stats.cpu_ms, renderer.renderTargetBytes());
    }
    EXPECT_EQ(liveGlObjects(), live_before);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryShippedBoard, ShippedBoardTest,
                         ::testing::ValuesIn(shippedBoardNamesOrNone()), caseName);

// ---------------------------------------------------------------------------------------------
// 2. Preset switching every few frames, through the quality switch, leaks nothing.

// A 2-line selector whose edges are given up front, replayed against the test's clock: what
// gpiod_v1_backend.cpp hands QualitySwitch, minus the kernel.
class ScriptedSelector final : public GpioLineSource {
 public:
  ScriptedSelector(unsigned initial, std::vector<EdgeEvent> events, const int64_t* now_ns)
      : levels_(initial), events_(std::move(events)), now_ns_(now_ns) {}

  bool open(const GpioLineRequest& wiring, std::string* error) override {
    if (wiring.lines.size() != 2) {
      *error = "scripted selector: wants 2 lines";
      return false;
    }
    return true;
  }
  bool readLevels(unsigned* levels, std::string*) override {
    *levels = levels_;
    return true;
  }
  bool readEvents(std::vector<EdgeEvent>* events, std::string*) override {
    while (next_ < events_.size() && events_[next_].timestamp_ns <= *now_ns_) {
      const EdgeEvent& e = events_[next_++];
      levels_ = e.rising ? (levels_ | (1u << e.bit)) : (levels_ & ~(1u << e.bit));
      events->push_back(e);
    }
    return true;
  }
  std::vector<std::string> describeLines() const override { return {"scripted", "scripted"}; }

 private:
  unsigned levels_;
  std::vector<EdgeEvent> events_;
  std::size_t next_ = 0;
  const int64_t* now_ns_;
};

// Moves the selector from code `from` to code `to` starting at `t_ns` the way a rotary switch
// does: each changing contact bounces twice (2 ms apart, well inside the debounce time), and the
// second bit lands 3 ms after the first, so the in-between code exists briefly.
void moveSelector(unsigned from, unsigned to, int64_t t_ns, std::vector<EdgeEvent>* events) {
  constexpr int64_t kMs = 1000000;
  int64_t t = t_ns;
  for (unsigned bit = 0; bit < 2; ++bit) {
    const bool was = (from >> bit) & 1u;
    const bool now = (to >> bit) & 1u;
    if (was == now) continue;
    events->push_back({bit, now, t});
    events->push_back({bit, was, t + 1 * kMs});
    events->push_back({bit, now, t + 2 * kMs});
    t += 3 * kMs;
  }
}

class PresetSwitchTest : public test::GlTest {};

TEST_F(PresetSwitchTest, SwitchingEveryFiveFramesLeaksNoGlObjectsOrMemory) {
  constexpr int kFrames = 300;
  constexpr int kFramesPerPreset = 5;
  constexpr int kMeasuredFrames = 100;  // compared with the 100 before; the first 100 warm up
  constexpr double kMaxGrowthMiB = 8.0;

  // generic-mesa with its switch rewired as a 2-bit selector over its three presets.
  BoardConfig board = resolveBoardConfig("generic-mesa");
  fitBoardToContext(&board, caps());
  board.quality_switch.enabled = true;
  board.quality_switch.lines = {GpioLineRef{false, 17, ""}, GpioLineRef{false, 27, ""}};
  board.quality_switch.positions = {"low", "medium", "high", "high"};
  const std::vector<unsigned> cycle = {0, 1, 2};  // low, medium, high
  const int64_t period_ns = 1000000000LL / board.target_fps;
  const int64_t debounce_ns = int64_t{board.quality_switch.debounce_ms} * 1000000;
  // The move towards the preset of frame 5k starts 4 ms after frame 5k-2. Its last edge comes
  // 2 ms (one bit) or 5 ms (two bits) later, so it settles after frame 5k-1's poll and before
  // frame 5k's: every change must land exactly on frame 5k.
  constexpr int64_t kMoveOffsetNs = 4000000;
  ASSERT_GT(kMoveOffsetNs + 2000000 + debounce_ns, period_ns);
  ASSERT_LT(kMoveOffsetNs + 5000000 + debounce_ns, 2 * period_ns);
  std::vector<EdgeEvent> events;
  std::map<int, std::string> expected_change;  // frame -> preset
  unsigned code = cycle[0];
  for (int f = kFramesPerPreset; f < kFrames; f += kFramesPerPreset) {
    const unsigned next = cycle[(f / kFramesPerPreset) % cycle.size()];
    moveSelector(code, next, (f - 2) * period_ns + kMoveOffsetNs, &events);
    expected_change[f] = board.quality_switch.positions[next];
    code = next;
  }
  int64_t now_ns = 0;
  QualitySwitch quality_switch(board, std::make_unique<ScriptedSelector>(cycle[0], events, &now_ns),
                               0);
  ASSERT_TRUE(quality_switch.active());
  ASSERT_EQ(quality_switch.currentPreset(), "low") << "the position at start-up selects";

  // A smaller head mesh and a quarter of each preset's light-map and shadow-map sides keep 300
  // frames inside the test budget on llvmpipe; the sizes still differ per preset, so every
  // switch resizes every target, and blur passes, taps, dilation and hair shadows are the
  // board's own.
  const Scene scene = makeDefaultHeadScene({24, 256, 64, true});
  auto settingsOf = [&](const std::string& name) {
    RenderSettings s = settingsFor(board, board.preset(name));
    s.light_map_size /= 4;
    s.shadow_map_size /= 4;
    return s;
  };
  const int live_without_renderer = liveGlObjects();
  std::string preset = quality_switch.currentPreset();
  auto renderer = std::make_unique<Renderer>(caps(), scene, settingsOf(preset));

  std::map<int, std::string> changes;
  std::vector<int> live_at_boundary;                // after the old renderer is gone
  std::map<std::string, std::vector<int>> live_in;  // per preset, after its first frame
  // Resident memory at each switch boundary, once the old renderer is gone, by the preset left:
  // the same point of the cycle each time, so a leak shows as a shift of every sample, while
  // the driver's and the allocator's reuse of freed memory do not.
  struct RssSample {
    int frame;
    double mib;
  };
  std::map<std::string, std::vector<RssSample>> rss_left;
  double rss_peak_late = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int f = 0; f < kFrames; ++f) {
    now_ns = f * period_ns;
    bool rebuilt = false;
    if (auto change = quality_switch.pollPresetChange(now_ns)) {
      changes[f] = *change;
      renderer.reset();
      live_at_boundary.push_back(liveGlObjects());
      rss_left[preset].push_back({f, residentMiB(/*trim=*/true)});
      preset = *change;
      renderer = std::make_unique<Renderer>(caps(), scene, settingsOf(preset));
      rebuilt = true;
    }
    renderer->renderFrame();
    ASSERT_EQ(renderer->plan().count(PassKind::kBlur), board.preset(preset).blur_passes)
        << "frame " << f << ", preset " << preset;
    if (rebuilt || f == 0) live_in[preset].push_back(liveGlObjects());
    if (f >= kFrames - kMeasuredFrames) rss_peak_late = std::max(rss_peak_late, residentMiB());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(quality_switch.takeWarnings().empty());
  EXPECT_EQ(changes, expected_change) << "each move takes effect at the frame it settles by";

  // Every boundary: the old renderer's objects are all gone before the new one makes its own.
  ASSERT_FALSE(live_at_boundary.empty());
  for (std::size_t i = 0; i < live_at_boundary.size(); ++i) {
    EXPECT_EQ(live_at_boundary[i], live_without_renderer) << "switch " << i;
  }
  // And a preset, each time it comes back, holds exactly what it held the first time.
  for (const auto& [name, counts] : live_in) {
    for (int c : counts) EXPECT_EQ(c, counts.front()) << "preset " << name;
    std::printf("preset %s: %d live GL objects after its first frame, %zu times\n", name.c_str(),
                counts.front(), counts.size());
  }
  renderer.reset();
  EXPECT_EQ(liveGlObjects(), live_without_renderer);

  // Resident memory: the median at the boundaries of the last kMeasuredFrames against the
  // median of the 100 frames before them, per preset left.
  const int late_from = kFrames - kMeasuredFrames;
  const int early_from = late_from - 100;
  std::printf("%zu switches over %d frames in %.1f s; %d live GL objects without a renderer\n",
              changes.size(), kFrames, seconds, live_without_renderer);
  for (const auto& [name, samples] : rss_left) {
    std::vector<double> early, late;
    for (const RssSample& s : samples) {
      if (s.frame >= late_from) {
        late.push_back(s.mib);
      } else if (s.frame >= early_from) {
        early.push_back(s.mib);
      }
    }
    ASSERT_FALSE(early.empty() || late.empty()) << name;
    const double growth = median(late) - median(early);
    std::printf(
        "resident after leaving %s: median %.1f MiB in frames %d..%d, %.1f MiB in "
        "%d..%d (growth %.2f MiB, max %.1f MiB)\n",
        name.c_str(), median(early), early_from, late_from - 1, median(late), late_from,
        kFrames - 1, growth, *std::max_element(late.begin(), late.end()));
    if (!test::underAddressSanitizer()) {  // see sanitizer.hpp: ASan's quarantine stays resident
      EXPECT_LT(growth, kMaxGrowthMiB) << "after leaving preset " << name;
    }
  }
  std::printf("peak resident over frames %d..%d: %.1f MiB\n", late_from, kFrames - 1,
              rss_peak_late);
}

// ---------------------------------------------------------------------------------------------
// 3. The real libgpiod on a machine without GPIO chips: a board whose switch is wired.

class SwitchFaultTest : public test::GlTest {
 protected:
  void SetUp() override {
    test::GlTest::SetUp();
    if (machineHasGpioChips()) GTEST_SKIP() << "this machine has /dev/gpiochip*; test is for CI";
  }
};

TEST_F(SwitchFaultTest, MissingChipWarnsOnceKeepsTheDefaultAndRenders) {
  BoardConfig board = resolveBoardConfig("rpi4");
  ASSERT_TRUE(board.quality_switch.enabled);
  fitBoardToContext(&board, caps());

  QualitySwitch quality_switch(board, makeSystemLineSource(), monotonicNowNs());
  EXPECT_FALSE(quality_switch.active());
  ASSERT_EQ(quality_switch.currentPreset(), board.default_preset);
  const std::vector<std::string> warnings = quality_switch.takeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].find('\n'), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("'" + board.quality_switch.chip + "'"), std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("default preset '" + board.default_preset + "'"), std::string::npos)
      << warnings[0];
  std::printf("warning: %s\n", warnings[0].c_str());

  const QualityPreset& preset = board.preset(quality_switch.currentPreset());
  Renderer renderer(caps(), makeDefaultHeadScene(), settingsFor(board, preset));
  for (int f = 0; f < 3; ++f) {
    EXPECT_FALSE(quality_switch.pollPresetChange(monotonicNowNs()).has_value());
    renderer.renderFrame();
  }
  EXPECT_TRUE(quality_switch.takeWarnings().empty()) << "the fault is reported once";
  EXPECT_EQ(renderer.plan().count(PassKind::kBlur), preset.blur_passes);
  EXPECT_EQ(nonFinite(renderer.lightMapLinear()), 0);
  EXPECT_GT(headPixels(renderer.finalImageRgba8()), kWidth * kHeight / 10);
}

// The same through skinrender, as a kiosk would start it: exit 0, one warning, preset medium.
TEST_F(SwitchFaultTest, SkinrenderOnRpi4WarnsOnceAndWritesTheImage) {
  const char* platform = std::getenv("SKIN_TEST_PLATFORM");
  const std::string dir = ::testing::TempDir();
  // Per platform: CTest runs the EGL and OSMesa instances of this test in parallel.
  const std::string tag = std::string(platform ? platform : "egl") + "_" + std::to_string(getpid());
  const std::string png = dir + "board_render_rpi4_" + tag + ".png";
  const std::string log = dir + "board_render_rpi4_" + tag + ".log";
  std::remove(png.c_str());
  const std::string command = std::string(SKINRENDER_EXE) + " render --board rpi4 --size 160x96" +
                              " --frames 3 --platform " + (platform ? platform : "egl") +
                              " --out " + png + " 2> " + log;
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(log);
  std::string line;
  std::vector<std::string> warning_lines;
  bool default_preset = false;
  while (std::getline(in, line)) {
    if (line.find("warning:") != std::string::npos) warning_lines.push_back(line);
    if (line.find("board rpi4, preset medium") != std::string::npos) default_preset = true;
  }
  ASSERT_EQ(warning_lines.size(), 1u);
#ifdef SKIN_HAVE_GPIOD
  const char* expected = "quality switch: cannot open GPIO chip 'pinctrl-bcm2711'";
#else
  const char* expected = "built without libgpiod";
#endif
  EXPECT_NE(warning_lines[0].find(expected), std::string::npos) << warning_lines[0];
  EXPECT_TRUE(default_preset) << "see " << log;
  EXPECT_TRUE(std::filesystem::exists(png));
}

// ---------------------------------------------------------------------------------------------
// 4. The resolver every command calls (no GL): board -> preset -> command line, the platform
// and the quality switch's source.

TEST(SettingsResolver, OverridesWinOverThePresetWhichWinsOverTheBoard) {
  const BoardConfig board = loadBoard("generic-mesa", {});
  const QualityPreset& low = board.preset("low");
  const RenderSettings plain = resolveRenderSettings(board, "low", {});
  EXPECT_EQ(plain.width, board.output_width);
  EXPECT_EQ(plain.height, board.output_height);
  EXPECT_EQ(plain.light_map_format, board.light_map_format);
  EXPECT_EQ(plain.light_map_size, low.light_map_size);
  EXPECT_EQ(plain.blur_passes, low.blur_passes);
  EXPECT_EQ(plain.poisson_taps, low.poisson_taps);
  EXPECT_EQ(plain.shadow_map_size, low.shadow_map_size);
  EXPECT_EQ(plain.dilation, low.dilation);
  EXPECT_EQ(plain.technique, Technique::kTextureSpace) << "no board or preset sets it";
  EXPECT_TRUE(plain.cull);

  SettingsOverrides typed;
  typed.size = ImageSize{320, 200};
  typed.light_map_size = 256;
  typed.blur_passes = low.blur_passes + 3;
  typed.technique = Technique::kPlain;
  typed.cull = false;
  const RenderSettings s = resolveRenderSettings(board, "low", typed);
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 200);
  EXPECT_EQ(s.light_map_size, 256);
  EXPECT_EQ(s.blur_passes, low.blur_passes + 3);
  EXPECT_EQ(s.technique, Technique::kPlain);
  EXPECT_FALSE(s.cull);
  EXPECT_EQ(s.poisson_taps, low.poisson_taps) << "not overridden: the preset's";
  EXPECT_EQ(s.shadow_map_size, low.shadow_map_size);
  EXPECT_EQ(s.hair_shadows, low.hair_shadows);
}

TEST(SettingsResolver, PlatformIsTheBoardsUnlessGiven) {
  const BoardConfig rpi4 = loadBoard("rpi4", {});
  ASSERT_EQ(rpi4.egl_platform, EglPlatformPreference::kEgl);
  EXPECT_EQ(platformFor(rpi4, std::nullopt), PlatformChoice::kEgl);
  EXPECT_EQ(platformFor(rpi4, PlatformChoice::kAuto), PlatformChoice::kAuto) << "--platform wins";
  EXPECT_EQ(platformFor(rpi4, PlatformChoice::kOsMesa), PlatformChoice::kOsMesa);
  BoardConfig osmesa_board = rpi4;
  osmesa_board.egl_platform = EglPlatformPreference::kOsmesa;
  EXPECT_EQ(platformFor(osmesa_board, std::nullopt), PlatformChoice::kOsMesa);
  SetupRequest request;
  request.board = "generic-mesa";
  EXPECT_EQ(resolveBeforeContext(request).platform, PlatformChoice::kAuto);
}

TEST(SettingsResolver, QualityMustNameAPresetOfTheBoardBeforeAnyContext) {
  EXPECT_THROW(loadBoard("generic-mesa", {"ultra", ""}), ConfigError);
  EXPECT_EQ(loadBoard("generic-mesa", {"low", ""}).name, "generic-mesa");
}

TEST(SettingsResolver, FrameRateIsTheBoardsElseThirty) {
  EXPECT_EQ(frameRateHzOf(loadBoard("jetson-orin-nano", {})), 60);
  EXPECT_EQ(frameRateHzOf(BoardConfig{}), kDefaultFrameRateHz);
  EXPECT_EQ(kDefaultFrameRateHz, 30);
}

TEST(QualitySelection, QualityOverridesAWiredSwitchWhichIsNotRead) {
  const BoardConfig rpi4 = loadBoard("rpi4", {});
  ASSERT_TRUE(rpi4.quality_switch.enabled);
  SimulatedClock clock;
  EXPECT_EQ(qualitySwitchSourceFor(rpi4, {"low", ""}, &clock), nullptr);
  QualitySelection selection = openQualitySelection(rpi4, {"low", ""}, &clock);
  EXPECT_EQ(selection.preset(), "low");
  EXPECT_TRUE(selection.qualityOverridesSwitch());
  EXPECT_FALSE(selection.pollPresetChange().has_value());
  EXPECT_TRUE(selection.takeWarnings().empty());
}

TEST(QualitySelection, NoSwitchWiredMeansTheDefaultPreset) {
  BoardConfig board = loadBoard("generic-mesa", {});
  board.quality_switch.enabled = false;
  SimulatedClock clock;
  EXPECT_EQ(qualitySwitchSourceFor(board, {}, &clock), nullptr);
  const QualitySelection selection = openQualitySelection(board, {}, &clock);
  EXPECT_EQ(selection.preset(), board.default_preset);
  EXPECT_FALSE(selection.qualityOverridesSwitch());
}

TEST(QualitySelection, AScriptOnABoardWithoutASwitchIsABadOption) {
  BoardConfig board = loadBoard("generic-mesa", {});
  board.quality_switch.enabled = false;
  SimulatedClock clock;
  try {
    qualitySwitchSourceFor(board, {"", "/nonexistent/switch.txt"}, &clock);
    FAIL() << "expected BadOption";
  } catch (const BadOption& e) {
    EXPECT_NE(std::string(e.what()).find("--gpio-script /nonexistent/switch.txt: board "),
              std::string::npos)
        << e.what();
  }
  board.quality_switch.enabled = true;
  EXPECT_THROW(qualitySwitchSourceFor(board, {"", "/nonexistent/switch.txt"}, &clock), BadOption)
      << "a script that cannot be read";
}

// The script runs on the caller's frame clock: its edge at 100 ms selects the next preset once
// the debounce time has passed on that clock, whatever the wall clock does.
TEST(QualitySelection, AScriptedSwitchFollowsTheFrameClock) {
  BoardConfig board = loadBoard("generic-mesa", {});
  board.quality_switch.enabled = true;
  board.quality_switch.lines = {GpioLineRef{false, 17, ""}, GpioLineRef{false, 27, ""}};
  board.quality_switch.positions = {"low", "medium", "high", "high"};
  const std::string script =
      ::testing::TempDir() + "resolver_switch_" + std::to_string(getpid()) + ".txt";
  std::ofstream(script) << "initial 0\n100 0 1\n";
  SimulatedClock clock;
  QualitySelection selection = openQualitySelection(board, {"", script}, &clock);
  EXPECT_EQ(selection.preset(), "low");
  int changed_at_ms = -1;
  for (int ms = 0; ms <= 400 && changed_at_ms < 0; ms += 10) {
    clock.setMs(ms);
    if (auto change = selection.pollPresetChange()) {
      EXPECT_EQ(*change, "medium");
      changed_at_ms = ms;
    }
  }
  EXPECT_EQ(selection.preset(), "medium");
  EXPECT_GE(changed_at_ms, 100 + board.quality_switch.debounce_ms);
  EXPECT_LE(changed_at_ms, 100 + board.quality_switch.debounce_ms + 20);
  EXPECT_TRUE(selection.takeWarnings().empty());
  std::remove(script.c_str());
}

}  // namespace
}  // namespace skin
