// The kiosk loop: what a board running for months needs. Pose keys interpolate linearly; a
// soak with preset switches and LOD crossings grows neither GL objects nor resident memory;
// an unwritable dump directory costs one warning and no frames; SIGTERM ends the loop after
// the frame with everything released; SIGHUP re-reads the board file at the next frame, and a
// broken file (or a FIFO, /dev/zero, 200,000 '[', memory running out) costs one warning and
// changes nothing; whatever a frame, a dump or a reload throws is counted by kind and the loop
// goes on, and only a recovery that fails three times in a row ends it with exit code 1.
#include <gtest/gtest.h>

#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>
#include <nlohmann/json.hpp>
#include "sanitizer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>
#include <thread>

#include "base/image_io.hpp"
#include "gl/objects.hpp"
#include "kiosk/kiosk_dump.hpp"
#include "kiosk/kiosk_loop.hpp"
#include "kiosk/kiosk_pose_script.hpp"
#include "kiosk/kiosk_signals.hpp"
#include "kiosk/kiosk_stats.hpp"

namespace fs = std::filesystem;

namespace skin {
namespace {

// --- Pose script (no GL) -----------------------------------------------------------------

TEST(PoseScript, InterpolatesLinearlyBetweenKeysAndRepeats) {
  const auto keys = parsePoseScript(
      "# t orbit elev dist light_az light_el\n"
      "0  0   0  0.6  0  10\n"
      "10 90  20 1.6  40 30   # a comment\n"
      "20 180 0  0.6  80 10\n",
      "test");
  ASSERT_EQ(keys.size(), 3u);
  const PoseKey mid = samplePoseScript(keys, 5.0);
  EXPECT_DOUBLE_EQ(mid.orbit_deg, 45.0);
  EXPECT_DOUBLE_EQ(mid.elevation_deg, 10.0);
  EXPECT_DOUBLE_EQ(mid.distance_m, 1.1);
  EXPECT_DOUBLE_EQ(mid.light_azimuth_deg, 20.0);
  EXPECT_DOUBLE_EQ(mid.light_elevation_deg, 20.0);
  EXPECT_DOUBLE_EQ(samplePoseScript(keys, 10.0).orbit_deg, 90.0);  // exactly on a key
  EXPECT_DOUBLE_EQ(samplePoseScript(keys, 15.0).orbit_deg, 135.0);
  EXPECT_DOUBLE_EQ(samplePoseScript(keys, 25.0).orbit_deg, 45.0);  // the script repeats
}

TEST(PoseScript, OneKeyHoldsStill) {
  const auto keys = parsePoseScript("0 30 5 2.0 0 0\n", "test");
  EXPECT_DOUBLE_EQ(samplePoseScript(keys, 123.0).orbit_deg, 30.0);
  EXPECT_DOUBLE_EQ(samplePoseScript(keys, 123.0).distance_m, 2.0);
}

TEST(PoseScript, RejectsMalformedScriptsNamingTheLine) {
  auto error = [](const std::string& text) {
    try {
      parsePoseScript(text, "poses.txt");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("0 0 0 0.6 0\n").rfind("poses.txt:1: expected", 0), 0u);
  EXPECT_NE(error("0 0 0 0.6 0 0\n5 0 0 0.6 0 0\n5 0 0 0.6 0 0\n").find(":3: time"),
            std::string::npos);
  EXPECT_NE(error("1 0 0 0.6 0 0\n").find("first key must be at time 0"), std::string::npos);
  EXPECT_NE(error("0 0 0 -1 0 0\n").find("distance_m"), std::string::npos);
  EXPECT_NE(error("# only a comment\n").find("no pose keys"), std::string::npos);
}

TEST(PoseScript, LightDirectionAtZeroAzimuthFacesPlusZ) {
  const glm::vec3 d = lightDirectionFrom(0.0, 0.0);
  EXPECT_NEAR(d.z, 1.0f, 1e-6f);
  const glm::vec3 side = lightDirectionFrom(90.0, 0.0);
  EXPECT_NEAR(side.x, 1.0f, 1e-6f);
}

TEST(FrameTimeHistogram, PercentilesAreBinUpperEdges) {
  FrameTimeHistogram h;
  for (int i = 1; i <= 100; ++i) h.add(i * 1.0 - 0.05);  // 0.95, 1.95, ... 99.95 ms
  EXPECT_NEAR(h.percentileMs(0.5), 50.0, 1e-9);
  EXPECT_NEAR(h.percentileMs(0.99), 99.0, 1e-9);
  h.clear();
  EXPECT_EQ(h.percentileMs(0.5), 0.0);
}

// --- The error log's rate limit (no GL) ------------------------------------------------------

TEST(KioskErrorLog, OneLinePerKindPerPeriodWhileTheCountGrows) {
  KioskErrorLog errors(60.0);
  const std::string first = errors.record(KioskErrorKind::kDump, "dump failed", 0.0);
  EXPECT_EQ(first, "dump failed [dump errors: 1; at most one line of a kind per 60 s]");
  EXPECT_EQ(errors.record(KioskErrorKind::kDump, "dump failed", 30.0), "");
  EXPECT_EQ(errors.record(KioskErrorKind::kDump, "dump failed", 59.9), "");
  // Another kind has its own period.
  EXPECT_NE(errors.record(KioskErrorKind::kGl, "GL error", 59.9), "");
  EXPECT_EQ(errors.record(KioskErrorKind::kDump, "dump failed", 60.0),
            "dump failed [dump errors: 4, 2 not logged since the last line; at most one line of "
            "a kind per 60 s]");
  EXPECT_EQ(errors.count(KioskErrorKind::kDump), 4);
  EXPECT_EQ(errors.count(KioskErrorKind::kGl), 1);
  EXPECT_EQ(errors.count(KioskErrorKind::kReload), 0);
  // A request a person made is answered every time, and restarts the period.
  EXPECT_NE(errors.record(KioskErrorKind::kReload, "SIGHUP: bad", 61.0, true), "");
  EXPECT_NE(errors.record(KioskErrorKind::kReload, "SIGHUP: bad", 61.5, true), "");
  EXPECT_EQ(errors.record(KioskErrorKind::kReload, "SIGHUP: out of memory", 62.0), "");
  EXPECT_EQ(errors.count(KioskErrorKind::kReload), 3);
}

TEST(KioskErrorLog, KindsHaveTheStatsFilesNames) {
  EXPECT_STREQ(kioskErrorKindName(KioskErrorKind::kGl), "gl");
  EXPECT_STREQ(kioskErrorKindName(KioskErrorKind::kPlatform), "platform");
  EXPECT_STREQ(kioskErrorKindName(KioskErrorKind::kDump), "dump");
  EXPECT_STREQ(kioskErrorKindName(KioskErrorKind::kReload), "reload");
  EXPECT_STREQ(kioskErrorKindName(KioskErrorKind::kOther), "other");
  EXPECT_STREQ(kioskErrorKindName(KioskErrorKind::kScene), "scene");
}

// --- Dumps on a disk that fills up (no GL) ----------------------------------------------------

class FrameDumperTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skin-dumper-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
  std::vector<std::uint8_t> rgba_ = std::vector<std::uint8_t>(4 * 4 * 4, 200);
};

// The write fails as a full disk does (errno ENOSPC) while `full` is set.
TEST_F(FrameDumperTest, FailedWriteRemovesTheOldestDumpBeforeTheNextWrite) {
  bool full = false;
  int refused_writes = 0;
  FrameDumper dumper(dir_.string(), 1000, [&](int fd, const void* bytes, std::size_t size) {
    if (full) {
      ++refused_writes;
      errno = ENOSPC;
      return static_cast<ssize_t>(-1);
    }
    return ::write(fd, bytes, size);
  });
  for (int f = 0; f < 3; ++f) EXPECT_EQ(dumper.dump(f, 4, 4, rgba_), "");
  full = true;
  // Frame 3: the write fails, frame 0 goes, the retry fails too: one warning, naming ENOSPC.
  const std::string warning = dumper.dump(3, 4, 4, rgba_);
  EXPECT_NE(warning.find("removing this run's oldest dumps to make room"), std::string::npos)
      << warning;
  EXPECT_NE(warning.find(std::strerror(ENOSPC)), std::string::npos) << warning;
  EXPECT_EQ(refused_writes, 2);
  EXPECT_EQ(files(), (std::vector<std::string>{"frame-00000001.png", "frame-00000002.png"}));
  // Frame 4: frame 1 goes before the write; the newest whole frame (2) always stays.
  EXPECT_EQ(dumper.dump(4, 4, 4, rgba_), "");  // warned once
  EXPECT_EQ(files(), (std::vector<std::string>{"frame-00000002.png"}));
  full = false;
  EXPECT_EQ(dumper.dump(5, 4, 4, rgba_), "");
  EXPECT_EQ(files(), (std::vector<std::string>{"frame-00000002.png", "frame-00000005.png"}));
  EXPECT_EQ(dumper.written(), 4);
  EXPECT_EQ(dumper.failed(), 2);
  EXPECT_EQ(dumper.evicted(), 2);
  EXPECT_FALSE(dumper.failing());
}

// A write that fails once is retried at once after the oldest dump goes: no frame is lost.
TEST_F(FrameDumperTest, OneFailedWriteCostsTheOldestDumpAndNoFrame) {
  int refuse_next = 0;
  FrameDumper dumper(dir_.string(), 1000, [&](int fd, const void* bytes, std::size_t size) {
    if (refuse_next > 0) {
      --refuse_next;
      errno = EIO;  // any write error, not only ENOSPC
      return static_cast<ssize_t>(-1);
    }
    return ::write(fd, bytes, size);
  });
  for (int f = 0; f < 2; ++f) EXPECT_EQ(dumper.dump(f, 4, 4, rgba_), "");
  refuse_next = 1;
  EXPECT_NE(dumper.dump(2, 4, 4, rgba_).find("to make room"), std::string::npos);
  EXPECT_EQ(files(), (std::vector<std::string>{"frame-00000001.png", "frame-00000002.png"}));
  EXPECT_EQ(dumper.written(), 3);
  EXPECT_EQ(dumper.failed(), 0);
  EXPECT_EQ(dumper.evicted(), 1);
}

// A folder that is gone is not a disk that is full: nothing is removed for it.
TEST_F(FrameDumperTest, OpenFailureRemovesNothing) {
  FrameDumper dumper(dir_.string(), 1000);
  EXPECT_EQ(dumper.dump(0, 4, 4, rgba_), "");
  FrameDumper elsewhere((dir_ / "gone").string(), 1000);
  EXPECT_NE(elsewhere.dump(1, 4, 4, rgba_).find("open failed"), std::string::npos);
  EXPECT_EQ(elsewhere.evicted(), 0);
  EXPECT_EQ(files(), (std::vector<std::string>{"frame-00000000.png"}));
}

// --- The headless loop (GL) ----------------------------------------------------------------

PlatformChoice testPlatform() {
  PlatformChoice choice = PlatformChoice::kEgl;
  const char* requested = std::getenv("SKIN_TEST_PLATFORM");
  if (requested) parsePlatformChoice(requested, &choice);
  return choice;
}

// Mesa's EGL dlcloses its DRI driver at eglTerminate. Under LeakSanitizer that unmaps the
// driver's globals before the check at exit, so what they still point to is reported as leaked
// from an "<unknown module>" that no suppression can name (or, with the addresses reused, from
// this binary). Opened once more with RTLD_NODELETE the driver stays mapped and its globals stay
// roots, as they are in a process that never terminates its display.
class KeepEglDriverLoadedUnderSanitizers : public ::testing::Environment {
 public:
  void SetUp() override {
    if (!test::underAddressSanitizer() || testPlatform() != PlatformChoice::kEgl) return;
    std::vector<std::string> attempts;
    const auto context = createHeadlessContext(PlatformChoice::kEgl, &attempts);
    std::ifstream maps("/proc/self/maps");
    for (std::string line; std::getline(maps, line);) {
      const std::size_t slash = line.find('/');
      if (slash == std::string::npos) continue;
      const std::string path = line.substr(slash);
      if (path.find("_dri.so") == std::string::npos && path.find("libgallium") == std::string::npos)
        continue;
      dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    }
  }
};
::testing::Environment* const kKeepEglDriverLoaded =
    ::testing::AddGlobalTestEnvironment(new KeepEglDriverLoadedUnderSanitizers);

class KioskTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testPlatform() == PlatformChoice::kOsMesa && !osmesaAvailable()) {
      GTEST_SKIP() << "this build has no OSMesa platform";
    }
    dir_ = fs::temp_directory_path() /
           ("skin-kiosk-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    writeBoard(testBoard());
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  // generic-mesa at a size llvmpipe runs in a few ms: 96x64, 64-texel light maps, and
  // a two-line switch whose four positions select low, medium, high, medium.
  nlohmann::json testBoard() const {
    std::ifstream in(std::string(SKIN_SOURCE_DIR) + "/board_configs/generic-mesa.json");
    nlohmann::json board = nlohmann::json::parse(in);
    board["name"] = "kiosk-test";
    board["output"] = {{"width", 96}, {"height", 64}};
    auto& p = board["presets"];
    p["low"]["light_map_size"] = 64;
    p["low"]["shadow_map_size"] = 64;
    p["low"]["poisson_taps"] = 4;
    p["medium"]["light_map_size"] = 64;
    p["medium"]["shadow_map_size"] = 128;
    p["medium"]["blur_passes"] = 1;
    p["medium"]["poisson_taps"] = 6;
    p["high"]["light_map_size"] = 64;
    p["high"]["shadow_map_size"] = 128;
    p["high"]["blur_passes"] = 2;
    p["high"]["poisson_taps"] = 8;
    p["high"]["lod"]["medium_distance_m"] = 1.5;
    p["high"]["lod"]["far_distance_m"] = 4.0;
    p["high"]["lod"]["medium_blur_passes"] = 1;
    board["quality_switch"]["enabled"] = true;
    board["quality_switch"]["lines"] = {17, 18};
    board["quality_switch"]["positions"] = {"low", "medium", "high", "medium"};
    return board;
  }

  // The test board with its switch disabled, so `default_preset` is the preset that runs.
  nlohmann::json switchlessBoard(const std::string& default_preset, int target_fps) const {
    nlohmann::json board = testBoard();
    board["quality_switch"]["enabled"] = false;
    board["default_preset"] = default_preset;
    board["target_fps"] = target_fps;
    return board;
  }

  // Written whole and renamed into place, as a deployment tool replaces a board file.
  void writeBoard(const nlohmann::json& board) { writeBoardText(board.dump(2)); }
  void writeBoardText(const std::string& text) {
    std::ofstream((dir_ / "board.json.new").string()) << text;
    fs::rename(dir_ / "board.json.new", dir_ / "board.json");
  }

  // Every 100 frames (at 30 fps) the switch moves to the next position: 0, 1, 2, 3, 0, ...
  std::string writeSwitchScript(int frames) {
    std::ofstream out((dir_ / "switch.txt").string());
    out << "initial 0\n";
    unsigned levels = 0;
    for (int block = 1; block * 100 < frames; ++block) {
      const unsigned next = static_cast<unsigned>(block % 4);
      const double ms = block * 100 * 1000.0 / 30.0 + 1.0;
      for (unsigned bit = 0; bit < 2; ++bit) {
        if (((levels ^ next) >> bit) & 1u)
          out << ms << " " << bit << " " << ((next >> bit) & 1u) << "\n";
      }
      levels = next;
    }
    return (dir_ / "switch.txt").string();
  }

  // The camera goes out to 12 m and back every 20 s: near -> medium (1.5 m) -> far (4 m) -> back.
  std::string writePoseScript() {
    std::ofstream out((dir_ / "poses.txt").string());
    out << "0 0 0 0.6 30 20\n10 180 10 12.0 30 20\n20 360 0 0.6 30 20\n";
    return (dir_ / "poses.txt").string();
  }

  KioskOptions smallKiosk() {
    KioskOptions o;
    o.board = (dir_ / "board.json").string();
    o.platform = testPlatform();
    o.pace = false;
    o.frame_clock = true;
    o.status_every_s = 0.0;
    o.head = {8, 64, 32, true};
    return o;
  }

  fs::path dir_;
};

bool validPng(const fs::path& path, int* w, int* h) {
  DecodedImage image;
  std::string why;
  if (!readPngOrJpegFile(path, 4, &image, &why)) return false;
  *w = image.width;
  *h = image.height;
  return true;
}

TEST_F(KioskTest, SoakGrowsNeitherGlObjectsNorResidentMemory) {
  const int kFrames = [] {
    const char* n = std::getenv("SKIN_KIOSK_SOAK_FRAMES");
    return n ? std::atoi(n) : 3000;
  }();
  // Both points: a "medium" block of the switch script, the same phase of the 20 s pose loop,
  // and no read-back since the renderer was rebuilt (read-backs create their pass lazily).
  const int kWarm = 350, kEnd = 350 + 2400 * ((kFrames - 400) / 2400);
  KioskOptions o = smallKiosk();
  o.frames = kFrames;
  o.gpio_script = writeSwitchScript(kFrames);
  o.pose_script = writePoseScript();
  const int baseline = liveGlObjects();
  std::size_t rss_warm = 0, rss_end = 0;
  int gl_warm = 0, gl_end = 0;
  int bad_frames = 0;
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  hooks.on_frame = [&](std::int64_t f, const Renderer& r, const FrameStats& stats) {
    if (f == kWarm) {
      rss_warm = residentBytes();
      gl_warm = liveGlObjects();
    }
    if (f == kEnd) {
      rss_end = residentBytes();
      gl_end = liveGlObjects();
    }
    if (!std::isfinite(stats.gpu_ms) || !std::isfinite(stats.cpu_ms)) ++bad_frames;
    if (f % 100 == 50) {
      for (float v : r.lightMapLinear()) {
        if (!std::isfinite(v)) {
          ++bad_frames;
          break;
        }
      }
      const auto image = r.finalImageRgba8();
      std::size_t lit = 0;
      for (std::size_t i = 0; i < image.size(); i += 4)
        lit += image[i] + image[i + 1] + image[i + 2] > 0;
      if (lit == 0) ++bad_frames;  // an all-black frame: the head vanished
    }
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, kFrames);
  EXPECT_EQ(bad_frames, 0);
  EXPECT_GE(report.preset_changes, kFrames / 100 - 1);
  EXPECT_GT(report.lod_frames[0], 0);
  EXPECT_GT(report.lod_frames[1], 0);
  EXPECT_GT(report.lod_frames[2], 0);
  EXPECT_GT(report.reused_frames, 0);
  EXPECT_EQ(report.recoveries, 0);
  EXPECT_EQ(gl_end, gl_warm);
  EXPECT_EQ(liveGlObjects(), baseline);
  // Measured here: +2.9 MiB at 3000 frames and +2.4 MiB at 6000 (a plateau of allocator and
  // llvmpipe caches, not a slope); a leak of 1.6 KiB per frame would pass 4 MiB by frame 2750.
  const double growth_mib =
      (static_cast<double>(rss_end) - static_cast<double>(rss_warm)) / 1048576.0;
  if (!test::underAddressSanitizer()) {  // see sanitizer.hpp: ASan's quarantine stays resident
    EXPECT_LT(growth_mib, 4.0);
  }
  std::printf(
      "soak: %d frames, preset changes %d, LOD frames near/medium/far %lld/%lld/%lld, "
      "reused %lld; RSS warm-up (frame %d) %.1f MiB, end (frame %d) %.1f MiB; live GL "
      "objects %d and %d, after the loop %d (baseline %d); frame p50 %.1f ms p99 %.1f ms\n",
      kFrames, report.preset_changes, static_cast<long long>(report.lod_frames[0]),
      static_cast<long long>(report.lod_frames[1]), static_cast<long long>(report.lod_frames[2]),
      static_cast<long long>(report.reused_frames), kWarm, rss_warm / 1048576.0, kEnd,
      rss_end / 1048576.0, gl_warm, gl_end, liveGlObjects(), baseline, report.p50_ms,
      report.p99_ms);
}

int linesContaining(const std::vector<std::string>& lines, const std::string& text) {
  return static_cast<int>(std::count_if(lines.begin(), lines.end(), [&](const std::string& l) {
    return l.find(text) != std::string::npos;
  }));
}

nlohmann::json readJsonFile(const fs::path& path) {
  std::ifstream in(path.string());
  return nlohmann::json::parse(in);
}

int dumpWarnings(const std::vector<std::string>& lines) {
  int n = 0;
  for (const auto& l : lines) n += l.find("--dump-every") != std::string::npos;
  return n;
}

// As root, chmod 0555 does not stop writes: the directory is a symlink that is swapped for a
// link to a regular file mid-run (ENOTDIR for every write), the way a consumer that replaces
// the path would break it.
TEST_F(KioskTest, DumpDirectoryReplacedMidRunWarnsOnceAndKeepsRendering) {
  fs::create_directories(dir_ / "frames");
  std::ofstream((dir_ / "not-a-dir").string()) << "x";
  fs::create_directory_symlink(dir_ / "frames", dir_ / "dump");
  KioskOptions o = smallKiosk();
  o.quality = "low";
  o.frames = 30;
  o.dump_every = 1;
  o.dump_dir = (dir_ / "dump").string();
  o.keep = 100;
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 10) {
      fs::create_symlink(dir_ / "not-a-dir", dir_ / "dump.new");
      fs::rename(dir_ / "dump.new", dir_ / "dump");
    }
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 30);
  EXPECT_EQ(dumpWarnings(lines), 1);
  EXPECT_EQ(report.dump_warnings, 1);
  EXPECT_EQ(report.dumps_written, 10);
  EXPECT_EQ(report.dumps_failed, 20);
  int pngs = 0;
  for (const auto& entry : fs::directory_iterator(dir_ / "frames")) {
    int w = 0, h = 0;
    EXPECT_TRUE(validPng(entry.path(), &w, &h)) << entry.path();
    EXPECT_EQ(w, 96);
    EXPECT_EQ(h, 64);
    ++pngs;
  }
  EXPECT_EQ(pngs, 10);
}

// A full disk: a 48 KiB tmpfs (skipped where mounting is not allowed; the test after it fills
// a disk through the write hook everywhere).
TEST_F(KioskTest, FullDiskWarnsOnceAndKeepsCompleteFrames) {
  const fs::path mount_point = dir_ / "tiny";
  fs::create_directories(mount_point);
  if (mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=48k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << ")";
  }
  KioskOptions o = smallKiosk();
  o.quality = "low";
  o.frames = 40;
  o.dump_every = 1;
  o.dump_dir = mount_point.string();
  o.keep = 1000;
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  KioskReport report;
  const int code = runKioskLoop(o, hooks, &report);
  int pngs = 0, invalid = 0, temporaries = 0;
  for (const auto& entry : fs::directory_iterator(mount_point)) {
    if (entry.path().filename().string().front() == '.') {  // ".frame-N.png.XXXXXX"
      ++temporaries;
      continue;
    }
    int w = 0, h = 0;
    invalid += !validPng(entry.path(), &w, &h);
    ++pngs;
  }
  const bool last_frame_there = fs::exists(mount_point / FrameDumper::fileName(39));
  umount(mount_point.c_str());
  ASSERT_EQ(code, 0);
  EXPECT_EQ(report.frames, 40);
  // The disk filled (dumps were removed to make room) and dumping resumed to the last frame.
  EXPECT_GE(dumpWarnings(lines), 1);
  EXPECT_GT(report.dumps_evicted, 0);
  EXPECT_TRUE(last_frame_there);
  EXPECT_EQ(report.dumps_written + report.dumps_failed, 40);
  EXPECT_EQ(pngs, report.dumps_written - report.dumps_evicted);
  EXPECT_EQ(invalid, 0);
  EXPECT_EQ(temporaries, 0);
}

TEST_F(KioskTest, KeepsOnlyTheLastKDumps) {
  KioskOptions o = smallKiosk();
  o.quality = "low";
  o.frames = 12;
  o.dump_every = 2;
  o.dump_dir = (dir_ / "dumps").string();
  o.keep = 3;
  KioskHooks hooks;
  hooks.log = [](const std::string&) {};
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir_ / "dumps")) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"frame-00000006.png", "frame-00000008.png",
                                             "frame-00000010.png"}));
}

// A disk of room for about three frames, through the write hook: writes past it fail with
// ENOSPC as a full file system's do.
// The GPIO chip goes away at 0.5 s and comes back at 1.5 s (an expander's cable, a driver
// reload): rendering never stops, the preset stays, the switch re-opens with back-off, the
// position moved while it was gone takes effect, and the run's report counts the outage.
TEST_F(KioskTest, GpioChipThatDisappearsAndReturnsIsReopenedWhileRenderingGoesOn) {
  {
    std::ofstream out((dir_ / "switch.txt").string());
    out << "initial 0\n500 gone\n1000 1 1\n1500 back\n";
  }
  KioskOptions o = smallKiosk();
  o.frames = 120;  // 4 s at the board's 30 fps on the frame clock
  o.gpio_script = (dir_ / "switch.txt").string();
  std::vector<std::string> lines;
  KioskHooks hooks;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 120);
  EXPECT_EQ(report.recoveries, 0);
  EXPECT_EQ(report.gpio_outages, 1);
  EXPECT_EQ(report.gpio_reopens, 1);
  EXPECT_GE(report.gpio_reopen_attempts, 1);
  EXPECT_GE(report.preset_changes, 1);  // the edge scripted while the chip was away
}

TEST_F(KioskTest, FullDiskThroughTheWriteHookRemovesOldDumpsAndDumpingResumes) {
  KioskOptions o = smallKiosk();
  o.quality = "low";
  o.frames = 30;
  o.dump_every = 1;
  o.dump_dir = (dir_ / "dumps").string();
  o.keep = 1000;  // --keep alone would never free anything
  o.stats_json = (dir_ / "stats.json").string();
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  std::size_t capacity_bytes = 0;
  int refused_writes = 0;
  hooks.dump_write = [&](int fd, const void* bytes, std::size_t size) -> ssize_t {
    std::size_t used = 0;  // every file in the folder, the temporary being written included
    for (const auto& entry : fs::directory_iterator(dir_ / "dumps")) used += entry.file_size();
    if (capacity_bytes == 0) capacity_bytes = size * 7 / 2;  // the first frame sets the size
    if (used + size > capacity_bytes) {
      ++refused_writes;
      errno = ENOSPC;
      return -1;
    }
    return ::write(fd, bytes, size);
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 30);
  EXPECT_GT(refused_writes, 0);
  EXPECT_GT(report.dumps_evicted, 0);
  EXPECT_EQ(report.dumps_written + report.dumps_failed, 30);
  EXPECT_GE(report.dumps_written, 25);  // a frame is lost only when its retry fails too
  int pngs = 0, temporaries = 0;
  for (const auto& entry : fs::directory_iterator(dir_ / "dumps")) {
    if (entry.path().filename().string().front() == '.') {
      ++temporaries;
      continue;
    }
    int w = 0, h = 0;
    EXPECT_TRUE(validPng(entry.path(), &w, &h)) << entry.path();
    ++pngs;
  }
  EXPECT_EQ(temporaries, 0);
  EXPECT_EQ(pngs, report.dumps_written - report.dumps_evicted);
  EXPECT_TRUE(fs::exists(dir_ / "dumps" / FrameDumper::fileName(29)));  // dumping resumed
  EXPECT_EQ(linesContaining(lines, "to make room"), 1);
  const nlohmann::json stats = readJsonFile(dir_ / "stats.json");
  EXPECT_EQ(stats["dumps"]["evicted"], report.dumps_evicted);
  EXPECT_EQ(stats["dumps"]["written"], report.dumps_written);
}

// glReadPixels failing under the dump (issue 15: it reached std::terminate): the dump is lost,
// the context is rebuilt, the error counted as "dump", and the frames go on.
TEST_F(KioskTest, DumpGlErrorIsCountedAndRenderingGoesOn) {
  KioskOptions o = smallKiosk();
  o.quality = "low";
  o.frames = 20;
  o.dump_every = 1;
  o.dump_dir = (dir_ / "dumps").string();
  o.keep = 100;
  o.stats_json = (dir_ / "stats.json").string();
  const int baseline = liveGlObjects();
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  hooks.before_dump = [&](std::int64_t f) {
    if (f == 5 || f == 8) throw GlError("glReadPixels: GL_INVALID_OPERATION (injected)");
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 20);
  EXPECT_EQ(report.errors[static_cast<int>(KioskErrorKind::kDump)], 2);
  EXPECT_EQ(report.errors[static_cast<int>(KioskErrorKind::kGl)], 0);
  EXPECT_EQ(report.recoveries, 2);
  EXPECT_EQ(report.dumps_written, 18);
  EXPECT_FALSE(fs::exists(dir_ / "dumps" / FrameDumper::fileName(5)));
  EXPECT_TRUE(fs::exists(dir_ / "dumps" / FrameDumper::fileName(6)));
  EXPECT_TRUE(fs::exists(dir_ / "dumps" / FrameDumper::fileName(19)));
  // Two errors within a minute: one line, the count in the stats.
  EXPECT_EQ(linesContaining(lines, "dump: GL error: glReadPixels"), 1);
  const nlohmann::json stats = readJsonFile(dir_ / "stats.json");
  EXPECT_EQ(stats["errors"]["dump"], 2);
  EXPECT_EQ(stats["errors"]["gl"], 0);
  EXPECT_EQ(stats["recoveries"], 2);
  EXPECT_EQ(liveGlObjects(), baseline);
}

// Not a GL error: a frame that throws std::runtime_error or std::bad_alloc is counted as
// "other", the context rebuilt, and the loop goes on.
TEST_F(KioskTest, AnyExceptionFromAFrameIsCountedAndTheLoopGoesOn) {
  KioskOptions o = smallKiosk();
  o.quality = "low";
  o.frames = 20;
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  int thrown = 0;
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 4 && thrown == 0) {
      ++thrown;
      throw std::runtime_error("injected: not a GL error");
    }
    if (f == 9 && thrown == 1) {
      ++thrown;
      throw std::bad_alloc();
    }
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 20);
  EXPECT_EQ(report.errors[static_cast<int>(KioskErrorKind::kOther)], 2);
  EXPECT_EQ(report.recoveries, 2);
  EXPECT_EQ(linesContaining(lines, "injected: not a GL error"), 1);
}

// Recovery that fails three times in a row is the one way out with exit code 1; a recovery
// that fails twice and then works is not.
TEST_F(KioskTest, RecoveryThatFailsThreeTimesInARowExitsWithOne) {
  KioskOptions o = smallKiosk();
  o.quality = "low";
  o.frames = 20;
  o.stats_json = (dir_ / "stats.json").string();
  const int baseline = liveGlObjects();
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 3) throw GlError("injected: GL_CONTEXT_LOST");
  };
  int attempts = 0;
  hooks.before_recovery = [&]() {
    ++attempts;
    throw PlatformError("eglCreateContext: EGL_BAD_ALLOC (injected)");
  };
  KioskReport report;
  EXPECT_EQ(runKioskLoop(o, hooks, &report), 1);
  EXPECT_EQ(report.frames, 3);
  EXPECT_EQ(attempts, 3);
  EXPECT_EQ(linesContaining(lines, "recovery failed: eglCreateContext: EGL_BAD_ALLOC"), 3);
  EXPECT_EQ(linesContaining(lines, "giving up after 3 failed recoveries in a row"), 1);
  EXPECT_EQ(report.errors[static_cast<int>(KioskErrorKind::kGl)], 1);
  EXPECT_EQ(readJsonFile(dir_ / "stats.json")["errors"]["gl"], 1);
  EXPECT_EQ(liveGlObjects(), baseline);
}

TEST_F(KioskTest, RecoveryThatFailsTwiceThenWorksGoesOn) {
  KioskOptions o = smallKiosk();
  o.quality = "low";
  o.frames = 10;
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  int thrown = 0;
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 3 && thrown++ == 0) throw GlError("injected: GL_CONTEXT_LOST");
  };
  int attempts = 0;
  hooks.before_recovery = [&]() {
    if (++attempts <= 2) throw PlatformError("eglCreateContext: EGL_BAD_ALLOC (injected)");
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 10);
  EXPECT_EQ(attempts, 3);
  EXPECT_EQ(report.recoveries, 1);
  EXPECT_EQ(linesContaining(lines, "recovery failed"), 2);
}

TEST_F(KioskTest, GlErrorRebuildsTheContextAndResumes) {
  KioskOptions o = smallKiosk();
  o.quality = "medium";
  o.frames = 20;
  const int baseline = liveGlObjects();
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  int thrown = 0;
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 5 && thrown++ == 0) throw GlError("injected: GL_OUT_OF_MEMORY");
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 20);
  EXPECT_EQ(report.recoveries, 1);
  EXPECT_NE(lines.back().find("recoveries 1"), std::string::npos) << lines.back();
  EXPECT_EQ(liveGlObjects(), baseline);
}

TEST_F(KioskTest, SigtermEndsTheLoopAfterTheFrameAndReleasesEverything) {
  KioskOptions o = smallKiosk();
  o.quality = "medium";
  o.frames = 100000;  // a safety net: the signal must end it long before
  const int baseline = liveGlObjects();
  KioskSignalHandlers handlers;
  KioskHooks hooks;
  hooks.log = [](const std::string&) {};
  hooks.stop = &kioskSignals().stop;
  hooks.reload = &kioskSignals().reload;
  std::atomic<std::int64_t> rendered{0};
  int live_during = 0;
  hooks.on_frame = [&](std::int64_t f, const Renderer&, const FrameStats&) {
    rendered = f + 1;
    live_during = liveGlObjects();
  };
  std::atomic<bool> done{false};
  std::thread sender([&] {
    while (rendered.load() < 5 && !done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (done.load()) return;
    kill(getpid(), SIGTERM);
  });
  KioskReport report;
  const int code = runKioskLoop(o, hooks, &report);
  done = true;
  sender.join();
  EXPECT_EQ(code, 0);
  EXPECT_TRUE(report.stopped);
  EXPECT_EQ(kioskSignals().stop_signal.load(), SIGTERM);
  EXPECT_GE(report.frames, 5);
  EXPECT_LT(report.frames, 100);
  EXPECT_GT(live_during, baseline);
  EXPECT_EQ(liveGlObjects(), baseline);
}

// --- SIGHUP: the board file again, at the next frame boundary ------------------------------
// The tests raise() the signal from inside a frame: raise() runs the handler on this thread
// before it returns, so the frame the reload lands on is known.

// The preset a frame ran, told apart by the test board's presets at the near LOD these tests
// stay at: low has 64-texel shadows, high two blur passes, medium one.
std::string presetOfFrame(const Renderer& r) {
  const FramePlan& plan = r.plan();
  if (plan.shadow_map_size == 64) return "low";
  return plan.count(PassKind::kBlur) == 2 ? "high" : "medium";
}

// Hooks wired to the real signal handlers, recording the log lines and each frame's preset.
struct SignalledRun {
  KioskHooks hooks;
  std::vector<std::string> lines;
  std::vector<std::string> presets;
  SignalledRun() {
    hooks.log = [this](const std::string& line) { lines.push_back(line); };
    hooks.stop = &kioskSignals().stop;
    hooks.reload = &kioskSignals().reload;
    hooks.on_frame = [this](std::int64_t, const Renderer& r, const FrameStats&) {
      presets.push_back(presetOfFrame(r));
    };
  }
  SignalledRun(const SignalledRun&) = delete;
  SignalledRun& operator=(const SignalledRun&) = delete;
};

std::vector<std::string> warningLines(const std::vector<std::string>& lines) {
  std::vector<std::string> warnings;
  for (const auto& l : lines) {
    if (l.find("warning:") != std::string::npos) warnings.push_back(l);
  }
  return warnings;
}

TEST_F(KioskTest, SighupRereadsTheBoardFileAtTheNextFrame) {
  writeBoard(switchlessBoard("low", 30));
  KioskOptions o = smallKiosk();
  o.frames = 30;
  o.stats_json = (dir_ / "stats.json").string();
  const int baseline = liveGlObjects();
  KioskSignalHandlers handlers;
  SignalledRun run;
  KioskHooks& hooks = run.hooks;
  std::vector<std::string>& lines = run.lines;
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 10) {
      writeBoard(switchlessBoard("high", 60));
      raise(SIGHUP);
    }
  };
  const std::vector<std::string>& presets = run.presets;
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 30);
  EXPECT_FALSE(report.stopped);
  EXPECT_EQ(report.reloads, 1);
  EXPECT_EQ(report.preset, "high");
  // Frame 10 finishes on the board it started with; frame 11 is the first on the new one.
  ASSERT_EQ(presets.size(), 30u);
  EXPECT_EQ(std::count(presets.begin(), presets.begin() + 11, "low"), 11);
  EXPECT_EQ(std::count(presets.begin() + 11, presets.end(), "high"), 19);
  EXPECT_EQ(linesContaining(lines, "frame 11: SIGHUP: re-read"), 1);
  EXPECT_TRUE(warningLines(lines).empty()) << warningLines(lines).front();
  const nlohmann::json stats = readJsonFile(dir_ / "stats.json");
  EXPECT_EQ(stats["target_fps"], 60);
  EXPECT_EQ(stats["preset"], "high");
  EXPECT_EQ(stats["reloads"], 1);
  EXPECT_EQ(liveGlObjects(), baseline);
}

TEST_F(KioskTest, SighupWithABrokenBoardFileWarnsOnceAndKeepsTheBoardInUse) {
  writeBoard(switchlessBoard("low", 30));
  KioskOptions o = smallKiosk();
  o.frames = 30;
  o.stats_json = (dir_ / "stats.json").string();
  KioskSignalHandlers handlers;
  SignalledRun run;
  KioskHooks& hooks = run.hooks;
  std::vector<std::string>& lines = run.lines;
  std::size_t warnings_after_first = 0;
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 5) {  // cut off mid-write: not JSON
      writeBoardText("{\"name\": \"kiosk-test\", \"target_fps\": 6");
      raise(SIGHUP);
    }
    if (f == 10) warnings_after_first = warningLines(lines).size();
    if (f == 15) {  // JSON, but not a board: the default preset names none of its presets
      writeBoard(switchlessBoard("ultra", 60));
      raise(SIGHUP);
    }
  };
  const std::vector<std::string>& presets = run.presets;
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 30);
  EXPECT_EQ(report.recoveries, 0);
  EXPECT_EQ(report.reloads, 0);
  EXPECT_EQ(report.preset, "low");
  EXPECT_EQ(std::count(presets.begin(), presets.end(), "low"), 30);
  const auto warnings = warningLines(lines);
  EXPECT_EQ(warnings_after_first, 1u);
  ASSERT_EQ(warnings.size(), 2u);
  for (const auto& w : warnings) {
    EXPECT_NE(w.find("SIGHUP: " + (dir_ / "board.json").string()), std::string::npos) << w;
    EXPECT_NE(w.find("keeping the board config in use"), std::string::npos) << w;
  }
  EXPECT_NE(warnings[0].find("parse error"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("default_preset"), std::string::npos) << warnings[1];
  EXPECT_EQ(linesContaining(lines, "re-read"), 0);
  const nlohmann::json stats = readJsonFile(dir_ / "stats.json");
  EXPECT_EQ(stats["target_fps"], 30);
  EXPECT_EQ(stats["preset"], "low");
}

// What an attacker (or an accident) can leave at the board file's path, each followed by a
// SIGHUP: memory running out during the reload, a FIFO with no writer, a symlink to /dev/zero,
// 200,000 '['. Each costs one warning and a count under errors.reload; the board in use keeps
// rendering, and a good file after them is still picked up.
TEST_F(KioskTest, SighupWithHostileBoardFilesKeepsRenderingAndCountsEach) {
  writeBoard(switchlessBoard("low", 30));
  KioskOptions o = smallKiosk();
  o.frames = 40;
  o.stats_json = (dir_ / "stats.json").string();
  KioskSignalHandlers handlers;
  SignalledRun run;
  KioskHooks& hooks = run.hooks;
  const fs::path board = dir_ / "board.json";
  const fs::path fifo = dir_ / "board.fifo";
  // Should the FIFO's reader block, a writer that comes and goes releases it (and the test
  // fails on the time below) instead of hanging the run.
  std::atomic<bool> done{false};
  std::thread watchdog([&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!done.load() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (done.load()) return;
    const int writer = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (writer >= 0) ::close(writer);
  });
  hooks.before_reload = [&](std::int64_t f) {
    if (f == 6) throw std::bad_alloc();
  };
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 5) {  // a good file whose reload runs out of memory
      writeBoard(switchlessBoard("high", 30));
      raise(SIGHUP);
    }
    if (f == 10) {
      ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
      fs::remove(board);
      fs::create_symlink(fifo, board);
      raise(SIGHUP);
    }
    if (f == 15) {
      fs::remove(board);
      fs::create_symlink("/dev/zero", board);
      raise(SIGHUP);
    }
    if (f == 20) {
      fs::remove(board);
      writeBoardText(std::string(200000, '['));
      raise(SIGHUP);
    }
    if (f == 30) {
      writeBoard(switchlessBoard("medium", 30));
      raise(SIGHUP);
    }
  };
  const auto start = std::chrono::steady_clock::now();
  KioskReport report;
  const int code = runKioskLoop(o, hooks, &report);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  done = true;
  watchdog.join();
  ASSERT_EQ(code, 0);
  EXPECT_EQ(report.frames, 40);
  EXPECT_EQ(report.recoveries, 0);
  EXPECT_EQ(report.reloads, 1);
  EXPECT_EQ(report.errors[static_cast<int>(KioskErrorKind::kReload)], 4);
  ASSERT_EQ(run.presets.size(), 40u);
  EXPECT_EQ(std::count(run.presets.begin(), run.presets.begin() + 31, "low"), 31);
  EXPECT_EQ(std::count(run.presets.begin() + 31, run.presets.end(), "medium"), 9);
  const auto warnings = warningLines(run.lines);
  ASSERT_EQ(warnings.size(), 4u);
  EXPECT_NE(warnings[0].find("SIGHUP: out of memory (std::bad_alloc)"), std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[1].find("resolves to " + fs::canonical(fifo).string() +
                             ", a FIFO, not a regular file"),
            std::string::npos)
      << warnings[1];
  EXPECT_NE(warnings[2].find("resolves to /dev/zero, a character device, not a regular file"),
            std::string::npos)
      << warnings[2];
  EXPECT_NE(warnings[3].find("deeper than 32 levels"), std::string::npos) << warnings[3];
  for (const auto& w : warnings) {
    EXPECT_NE(w.find("keeping the board config in use"), std::string::npos) << w;
  }
  const nlohmann::json stats = readJsonFile(dir_ / "stats.json");
  EXPECT_EQ(stats["errors"]["reload"], 4);
  EXPECT_EQ(stats["reloads"], 1);
  EXPECT_EQ(stats["preset"], "medium");
  EXPECT_LT(wall_s, 30.0);  // 40 small frames; a blocked reload would hold it 60 s
}

// A reload that would leave --gpio-script with no switch to drive is refused whole: the
// switch in use keeps selecting presets.
TEST_F(KioskTest, SighupThatDropsTheSwitchKeepsTheSwitchInUse) {
  KioskOptions o = smallKiosk();
  o.frames = 150;
  o.gpio_script = writeSwitchScript(150);  // low, and medium from frame 100
  KioskSignalHandlers handlers;
  SignalledRun run;
  KioskHooks& hooks = run.hooks;
  std::vector<std::string>& lines = run.lines;
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 20) {
      nlohmann::json board = testBoard();
      board["quality_switch"]["enabled"] = false;
      writeBoard(board);
      raise(SIGHUP);
    }
  };
  const std::vector<std::string>& presets = run.presets;
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 150);
  EXPECT_EQ(report.reloads, 0);
  const auto warnings = warningLines(lines);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no quality switch wired"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("keeping the board config in use"), std::string::npos);
  EXPECT_EQ(report.preset_changes, 1);
  EXPECT_EQ(report.preset, "medium");
  ASSERT_EQ(presets.size(), 150u);
  EXPECT_EQ(presets[99], "low");
  EXPECT_EQ(presets[149], "medium");
}

// The frame rate is part of the board: after a reload to a faster target the loop paces to it.
TEST_F(KioskTest, SighupToAFasterTargetFpsPacesTheFollowingFrames) {
  writeBoard(switchlessBoard("low", 1));
  KioskOptions o = smallKiosk();
  o.pace = true;
  o.frames = 8;
  KioskSignalHandlers handlers;
  SignalledRun run;
  KioskHooks& hooks = run.hooks;
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 0) {
      writeBoard(switchlessBoard("low", 240));
      raise(SIGHUP);
    }
  };
  KioskReport report;
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(report.frames, 8);
  EXPECT_EQ(report.reloads, 1);
  // Frame 0 keeps its 1 s period; at 1 fps the other seven would take 7 s more, at 240 fps
  // they take their render time.
  EXPECT_GE(wall_s, 0.95);
  EXPECT_LT(wall_s, 3.0);
}

// With the frame clock, time goes on from the reload at the new rate instead of jumping to
// frame / new_fps: the camera keeps orbiting forwards at the same speed in degrees per second.
TEST_F(KioskTest, SighupToANewTargetFpsKeepsTheFrameClockContinuous) {
  writeBoard(switchlessBoard("low", 30));
  KioskOptions o = smallKiosk();
  o.frames = 20;
  o.orbit_speed_deg_s = 30.0;  // 1 degree a frame at 30 fps, 0.5 at 60
  KioskSignalHandlers handlers;
  SignalledRun run;
  KioskHooks& hooks = run.hooks;
  hooks.before_frame = [&](std::int64_t f) {
    if (f == 10) {
      writeBoard(switchlessBoard("low", 60));
      raise(SIGHUP);
    }
  };
  std::vector<double> orbit_deg;
  hooks.on_frame = [&](std::int64_t, const Renderer& r, const FrameStats&) {
    const glm::dvec3 eye = glm::dvec3(r.camera().position) - r.headCenter();
    orbit_deg.push_back(glm::degrees(std::atan2(eye.x, eye.z)));
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.reloads, 1);
  ASSERT_EQ(orbit_deg.size(), 20u);
  const double direction = orbit_deg[1] > orbit_deg[0] ? 1.0 : -1.0;
  for (std::size_t i = 1; i < orbit_deg.size(); ++i) {
    const double step = direction * (orbit_deg[i] - orbit_deg[i - 1]);
    EXPECT_NEAR(step, i <= 11 ? 1.0 : 0.5, 0.01) << "frame " << i;
  }
}

// Without --platform the board's egl_platform decides, as in render and bench: a board that
// asks for this test's platform gets it, whichever platform auto would have picked.
TEST_F(KioskTest, WithoutPlatformTheBoardsEglPlatformDecides) {
  const bool osmesa = testPlatform() == PlatformChoice::kOsMesa;
  nlohmann::json board = switchlessBoard("low", 30);
  board["egl_platform"] = osmesa ? "osmesa" : "egl";
  writeBoard(board);
  KioskOptions o = smallKiosk();
  o.platform.reset();
  o.frames = 2;
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  ASSERT_FALSE(lines.empty());
  const std::string expected = std::string("kiosk on ") + (osmesa ? "osmesa" : "egl") + " (";
  EXPECT_NE(lines[0].find(expected), std::string::npos) << lines[0];
}

// The LeakSanitizer step's canary, run only by tests/kiosk.cmake in sanitizer builds: a frame
// hook that leaks a copy of every frame's stats from our code, inside the loop, with Mesa's
// libraries loaded. Under tests/lsan_mesa.supp the leak must still be reported, so the
// suppressions cannot hide ours.
[[gnu::noinline]] void lsanCanaryLeak(const FrameStats& stats) {
  static_cast<void>(new FrameStats(stats));  // never deleted: the leak the step must report
}

TEST_F(KioskTest, DISABLED_LsanCanaryLeakFromOurCodeIsReported) {
  KioskOptions o = smallKiosk();
  o.quality = "low";
  o.frames = 10;
  KioskHooks hooks;
  hooks.log = [](const std::string&) {};
  hooks.on_frame = [](std::int64_t, const Renderer&, const FrameStats& stats) {
    lsanCanaryLeak(stats);
  };
  KioskReport report;
  ASSERT_EQ(runKioskLoop(o, hooks, &report), 0);
  EXPECT_EQ(report.frames, 10);
}

TEST_F(KioskTest, NoDrmDeviceIsOneClearErrorAndExitCodeTwo) {
  if (fs::exists("/dev/dri")) GTEST_SKIP() << "this machine has /dev/dri";
  KioskOptions o = smallKiosk();
  o.output = "kms:HDMI-A-1";
  o.quality = "low";  // the test board's switch is not read
  KioskHooks hooks;
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  KioskReport report;
  EXPECT_EQ(runKioskLoop(o, hooks, &report), 2);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(lines[0].find("/dev/dri") != std::string::npos ||
              lines[0].find("no KMS") != std::string::npos)
      << lines[0];
}

}  // namespace
}  // namespace skin
