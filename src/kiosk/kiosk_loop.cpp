#include "kiosk/kiosk_loop.hpp"

#include <sys/stat.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>
#include <thread>

#include "config/board_config.hpp"
#include "control/scripted_line_source.hpp"
#include "gl/capabilities.hpp"
#include "gl/gl.hpp"
#include "gl/objects.hpp"
#include "kiosk/kiosk_display.hpp"
#include "kiosk/kiosk_dump.hpp"
#include "kiosk/kiosk_pose_script.hpp"
#include "kiosk/kiosk_stats.hpp"
#include "render/camera_rig.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/input_error.hpp"
#include "setup/bad_option.hpp"
#include "setup/quality_selection.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {
namespace {

using Clock = std::chrono::steady_clock;

RenderSettings settingsFor(const BoardConfig& board, const std::string& preset,
                           const KioskDisplay& display, const KioskOptions& options) {
  SettingsOverrides overrides;
  overrides.msaa_samples = options.msaa_samples;
  overrides.size = options.size;  // headless only: prepare() refuses --size with kms
  if (display.width() > 0) {      // on a screen, frames are the mode's size
    overrides.size = ImageSize{display.width(), display.height()};
  }
  return resolveRenderSettings(board, preset, overrides);
}

// What stat() says of a file: a deployment tool that renames a new file into place gives it a
// new inode, an editor that rewrites it in place a new mtime or size.
struct FileIdentity {
  bool exists = false;
  dev_t device = 0;
  ino_t inode = 0;
  off_t size_bytes = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const FileIdentity& o) const {
    return exists == o.exists && device == o.device && inode == o.inode &&
           size_bytes == o.size_bytes && mtime_ns == o.mtime_ns;
  }
};

FileIdentity identityOf(const std::string& path) {
  FileIdentity id;
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return id;
  id.exists = true;
  id.device = info.st_dev;
  id.inode = info.st_ino;
  id.size_bytes = info.st_size;
  id.mtime_ns =
      static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1'000'000'000 + info.st_mtim.tv_nsec;
  return id;
}

// Which scene the kiosk shows, and its files as they were when it was read: a SIGHUP loads the
// scene again only when one of these changed.
struct SceneSource {
  std::string path;                      // "" = the built-in head
  std::string sidecar;                   // "" = the loader looks next to the scene
  std::vector<std::string> asset_roots;  // the board's, added to --asset-root's
  std::vector<FileIdentity> files;       // the scene and the side-car(s) the loader may read
  std::string board_source;              // for messages, not compared

  bool sameAs(const SceneSource& o) const {
    return path == o.path && sidecar == o.sidecar && asset_roots == o.asset_roots &&
           files == o.files;
  }
  std::string describe() const { return path.empty() ? "the built-in head" : path; }
};

// The files a load of `path` reads that a person edits: the scene and its side-car, given or
// where the loader looks for one (gltf_loader.hpp). Its buffers and images are not watched:
// touching the scene file reloads them too.
std::vector<FileIdentity> sceneFileIdentities(const std::string& path, const std::string& sidecar) {
  if (path.empty() || path.rfind("builtin:", 0) == 0) return {};
  std::vector<FileIdentity> ids = {identityOf(path)};
  if (!sidecar.empty()) {
    ids.push_back(identityOf(sidecar));
  } else {
    const std::filesystem::path p(path);
    ids.push_back(identityOf(path + ".skin.json"));
    ids.push_back(identityOf((p.parent_path() / p.stem()).string() + ".skin.json"));
  }
  return ids;
}

// The board's asset_roots join the command line's --asset-root for one load, exactly as if they
// had been given there: the loader takes them from its process-wide defaults.
class BoardAssetRootsForOneLoad {
 public:
  explicit BoardAssetRootsForOneLoad(const std::vector<std::string>& roots)
      : saved_(loadDefaults()) {
    LoadDefaults with = saved_;
    with.asset_roots.insert(with.asset_roots.end(), roots.begin(), roots.end());
    setLoadDefaults(with);
  }
  ~BoardAssetRootsForOneLoad() { setLoadDefaults(saved_); }
  BoardAssetRootsForOneLoad(const BoardAssetRootsForOneLoad&) = delete;
  BoardAssetRootsForOneLoad& operator=(const BoardAssetRootsForOneLoad&) = delete;

 private:
  LoadDefaults saved_;
};

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// Everything that lives on one GL context; rebuilt whole after a GL error or a reset.
// Why a SIGHUP read failed, in one line, and whether the input itself was at fault: a file's
// own errors (board ConfigError, BadOption, scene InputError) are answered on every SIGHUP, since
// a person sent it and needs the reason; anything else is logged as the rate limit allows. Call
// it only inside a catch block: it rethrows the exception being handled to classify it.
struct ReadFailure {
  std::string why;
  bool bad_input = false;
};
ReadFailure currentReadFailure() {
  try {
    throw;
  } catch (const ConfigError& e) {
    return {e.what(), true};
  } catch (const BadOption& e) {
    return {e.what(), true};
  } catch (const InputError& e) {
    return {e.what(), true};
  } catch (const std::bad_alloc&) {
    return {"out of memory (std::bad_alloc)", false};
  } catch (const std::exception& e) {
    return {e.what(), false};
  } catch (...) {
    return {"an exception that is not a std::exception", false};
  }
}

struct GpuState {
  std::unique_ptr<KioskDisplay> display;
  GlCapabilities caps;
  std::unique_ptr<Renderer> renderer;
};

class KioskLoop {
 public:
  KioskLoop(const KioskOptions& o, const KioskHooks& h, KioskReport* r)
      : o_(o), h_(h), report_(r) {}

  int run() {
    try {
      prepare();
      bringUp(/*first=*/true);
    } catch (const BadOption& e) {
      log(std::string("skinrender: ") + e.what());
      return 2;
    } catch (const ConfigError& e) {
      log(std::string("skinrender: ") + e.what());
      return 2;
    } catch (const InputError& e) {  // the scene, loaded before any context or display opens
      log(std::string("skinrender: ") + e.what());
      return 2;
    } catch (const KmsMasterError& e) {
      log(std::string("skinrender: ") + e.what());
      return kKmsMasterBusyExitCode;
    } catch (const KmsUnavailableError& e) {
      log(std::string("skinrender: ") + e.what());
      return 2;
    } catch (const PlatformError& e) {
      for (const auto& line : attempts_) log("skinrender: tried " + line);
      log(std::string("skinrender: ") + e.what());
      return 1;
    } catch (const GlError& e) {
      log(std::string("skinrender: GL error: ") + e.what());
      return 1;
    }
    const int code = loop();
    finish();
    return code;
  }

 private:
  void log(const std::string& line) const {
    if (h_.log) {
      h_.log(line);
    } else {
      std::cerr << line << "\n" << std::flush;
    }
  }
  void warn(const std::string& line) const { log("skinrender: warning: " + line); }

  void prepare() {
    std::string error;
    if (!parseOutputChoice(o_.output, &output_, &error)) throw BadOption(error);
    output_.kms_spec.display_timeout_s = o_.display_timeout_s;
    board_ = loadBoard(o_.board, qualityRequest());
    if (o_.size && output_.kms) {
      throw BadOption(
          "--size: with --output kms the frames are the display mode's size (choose "
          "it as kms:CONNECTOR@WxH)");
    }
    // Before any context or display: a bad scene is one line and exit code 2.
    scene_source_ = sceneSourceFor(board_);
    scene_ = loadScene(scene_source_);
    pickKeyLight();
    if (!o_.pose_script.empty()) {
      try {
        poses_ = loadPoseScript(o_.pose_script);
      } catch (const std::invalid_argument& e) {
        throw BadOption(std::string("--pose-script ") + e.what());
      }
    }
    if (o_.dump_every > 0) {
      struct stat info {};
      if (stat(o_.dump_dir.c_str(), &info) != 0 && mkdir(o_.dump_dir.c_str(), 0755) != 0) {
        throw BadOption("--dump-every " + o_.dump_dir + ": cannot create (" + std::strerror(errno) +
                        ")");
      }
      if (stat(o_.dump_dir.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
        throw BadOption("--dump-every " + o_.dump_dir + ": not a directory");
      }
      dumper_ = std::make_unique<FrameDumper>(o_.dump_dir, o_.keep, h_.dump_write);
    }
    period_ = framePeriod();
    openSwitch(switchSourceFor(board_));
  }

  QualityRequest qualityRequest() const { return {o_.quality, o_.gpio_script}; }

  // The motion turns the shadow caster, else the first light.
  void pickKeyLight() {
    key_light_ = 0;
    for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
      if (scene_.lights[i].casts_shadow) {
        key_light_ = i;
        break;
      }
    }
  }

  // --scene (with its --sidecar) wins over the board's scene; --sidecar alone goes with the
  // board's scene. The board's asset_roots count whichever scene it is.
  SceneSource sceneSourceFor(const BoardConfig& board) const {
    SceneSource source;
    source.board_source = board.source;
    if (!o_.scene_path.empty()) {
      source.path = o_.scene_path;
      source.sidecar = o_.sidecar;
    } else {
      source.path = board.scene.path;
      source.sidecar = o_.sidecar.empty() ? board.scene.sidecar : o_.sidecar;
    }
    source.asset_roots = board.scene.asset_roots;
    source.files = sceneFileIdentities(source.path, source.sidecar);
    return source;
  }

  // The same load as `render --scene` (loadSceneOrDefault); throws InputError in one line.
  Scene loadScene(const SceneSource& source) const {
    if (source.path.empty()) {
      if (!source.sidecar.empty()) {
        throw InputError("--sidecar " + source.sidecar +
                         ": needs --scene or a board file that names a scene");
      }
      return makeDefaultHeadScene(o_.head);
    }
    for (const std::string& root : source.asset_roots) {
      if (!std::filesystem::is_directory(root)) {
        throw InputError(source.board_source + ": asset_roots: '" + root + "' is not a folder");
      }
    }
    const BoardAssetRootsForOneLoad roots(source.asset_roots);
    return loadSceneOrDefault(source.path, source.sidecar);
  }

  // Throws before the switch in use is touched, so a refused reload keeps it.
  std::unique_ptr<GpioLineSource> switchSourceFor(const BoardConfig& board) {
    return qualitySwitchSourceFor(board, qualityRequest(), &switch_clock_);
  }

  // The preset: --quality, else the switch's position, else the board's default.
  void openSwitch(std::unique_ptr<GpioLineSource> source) {
    // The counts of the switch being replaced go into the run's totals before it is gone.
    if (quality_) {
      if (const SwitchFaultCounts* faults = quality_->switchFaults()) {
        gpio_totals_.outages += faults->outages;
        gpio_totals_.reopen_attempts += faults->reopen_attempts;
        gpio_totals_.reopens += faults->reopens;
      }
    }
    quality_.reset();  // releases the GPIO lines before they are requested again
    quality_.emplace(board_, qualityRequest(), std::move(source), &switch_clock_);
    for (const auto& w : quality_->takeWarnings()) warn(w);
    preset_ = quality_->preset();
  }

  // A context, the board fitted to it, and a renderer at the current preset.
  void bringUp(bool first) {
    releaseGpu();
    attempts_.clear();
    gpu_.display = openKioskDisplay(output_, platformFor(board_, o_.platform), &attempts_);
    gpu_.display->setTargetFps(board_.target_fps);
    gpu_.caps = detectCapabilities(gpu_.display->context());
    if (first) {
      log("skinrender: kiosk on " + std::string(gpu_.display->context().platformName()) + " (" +
          gpu_.display->context().detail() + "), GL_RENDERER " + gpu_.caps.renderer);
    }
    const auto fit_warnings = fitBoard();
    if (first) {
      for (const auto& w : fit_warnings) warn(w);
    }
    buildRenderer();
    if (first) {
      log("skinrender: kiosk board " + board_.name + ", preset " + preset_ + ", " +
          std::to_string(width_) + "x" + std::to_string(height_) + ", target " +
          std::to_string(board_.target_fps) + " fps, output " + o_.output + ", scene " +
          scene_source_.describe());
    }
  }

  // The board, lowered to what this context can run.
  std::vector<std::string> fitBoard() {
    fitted_ = board_;
    return fitBoardToContext(&fitted_, gpu_.caps);
  }

  void buildRenderer() {
    gpu_.renderer.reset();  // the old preset's targets go before the new ones exist
    RenderSettings settings = settingsFor(fitted_, preset_, *gpu_.display, o_);
    for (const auto& w : fitSettingsToContext(&settings, gpu_.caps)) warn(w);
    width_ = settings.width;
    height_ = settings.height;
    gpu_.renderer = std::make_unique<Renderer>(gpu_.caps, scene_, settings);
    if (!have_base_orbit_) {
      base_orbit_ = orbitOf(scene_.camera, gpu_.renderer->headCenter());
      base_light_ =
          scene_.lights.empty() ? glm::vec3(0, 0, 1) : scene_.lights[key_light_].direction;
      have_base_orbit_ = true;
    }
    last_light_ = glm::vec3(0.0f);  // the new renderer gets the lights on its first frame
  }

  Clock::duration framePeriod() const {
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(1.0 / frameRateHzOf(board_)));
  }

  // Simulated time: frames at the board's target_fps, counted from the last change of rate.
  double frameClockS(std::int64_t frame) const {
    return clock_origin_s_ +
           static_cast<double>(frame - clock_origin_frame_) / frameRateHzOf(board_);
  }

  double motionTimeS(std::int64_t frame) const {
    if (o_.frame_clock) return frameClockS(frame);
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

  void applyMotion(std::int64_t frame) {
    Renderer& r = *gpu_.renderer;
    const double t = motionTimeS(frame);
    OrbitCamera orbit = base_orbit_;
    glm::vec3 light = base_light_;
    if (!poses_.empty()) {
      const PoseKey pose = samplePoseScript(poses_, t);
      orbit.orbit_deg = pose.orbit_deg;
      orbit.elevation_deg = pose.elevation_deg;
      orbit.distance_m = pose.distance_m;
      light = lightDirectionFrom(pose.light_azimuth_deg, pose.light_elevation_deg);
    } else {
      orbit.orbit_deg += o_.orbit_speed_deg_s * t;
      const float angle = static_cast<float>(glm::radians(o_.light_speed_deg_s * t));
      light = glm::vec3(std::cos(angle) * light.x + std::sin(angle) * light.z, light.y,
                        -std::sin(angle) * light.x + std::cos(angle) * light.z);
    }
    r.setCamera(orbitCameraAround(r.headCenter(), r.headRadius(), orbit));
    // New lights force a light-map refresh, so they are set only when they moved (a still
    // light keeps the far LOD's reuse).
    if (!scene_.lights.empty() && glm::length(light - last_light_) > 1e-6f) {
      std::vector<DirectionalLight> lights = scene_.lights;
      lights[key_light_].direction = glm::normalize(light);
      r.setLights(lights);
      last_light_ = light;
    }
  }

  void pollSwitch(std::int64_t frame) {
    if (!quality_) return;  // a reload that failed between releasing and re-opening the switch
    switch_clock_.setMs(frameClockS(frame) * 1000.0);
    if (auto change = quality_->pollPresetChange()) {
      preset_ = *change;
      buildRenderer();
      ++report_->preset_changes;
      log("skinrender: frame " + std::to_string(frame) + ": quality switch selects preset " +
          preset_);
    }
    for (const auto& w : quality_->takeWarnings()) warn(w);
  }

  // The clock the error log's period runs on: the frame clock where motion uses it, so a test
  // run is the same at any speed.
  double errorClockS(std::int64_t frame) const {
    if (o_.frame_clock) return frameClockS(frame);
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

  // Counts an error that needs no recovery and logs it as the rate limit allows.
  void logError(KioskErrorKind kind, std::int64_t frame, const std::string& what) {
    const std::string line = errors_.record(kind, what, errorClockS(frame));
    if (!line.empty()) warn(line);
  }

  struct FreshBoard {
    BoardConfig board;
    std::unique_ptr<GpioLineSource> source;
  };

  // SIGHUP, first half: everything that bad input (or memory running out) can break happens
  // before the board in use is touched, so a refused reload costs one warning and changes
  // nothing. Never throws. A file's own errors are answered on every SIGHUP (a person sent it
  // and needs the reason); anything else is logged as the rate limit allows. Both are counted.
  std::optional<FreshBoard> readFreshBoard(std::int64_t frame) {
    try {
      FreshBoard fresh;
      fresh.board = loadBoard(o_.board, qualityRequest());
      fresh.source = switchSourceFor(fresh.board);
      if (h_.before_reload) h_.before_reload(frame);
      return fresh;
    } catch (...) {
      const ReadFailure failure = currentReadFailure();
      const std::string line = errors_.record(
          KioskErrorKind::kReload, "SIGHUP: " + failure.why + "; keeping the board config in use",
          errorClockS(frame), failure.bad_input);
      if (!line.empty()) warn(line);
      return std::nullopt;
    }
  }

  struct FreshScene {
    Scene scene;
    SceneSource source;
  };

  // SIGHUP, the scene: loaded whole, only when its path or one of its files changed, before the
  // scene in use is touched. Never throws; a scene that fails to load leaves the one in use, and
  // the next SIGHUP tries again (a person fixes the file and signals again).
  std::optional<FreshScene> readFreshScene(std::int64_t frame, const BoardConfig& board) {
    std::string named = "?";
    try {
      SceneSource source = sceneSourceFor(board);
      named = source.describe();
      if (source.sameAs(scene_source_)) return std::nullopt;
      Scene scene = loadScene(source);
      return FreshScene{std::move(scene), std::move(source)};
    } catch (...) {
      const ReadFailure failure = currentReadFailure();
      const std::string line =
          errors_.record(KioskErrorKind::kScene,
                         "SIGHUP: scene " + named + ": " + failure.why +
                             "; keeping the scene in use (" + scene_source_.describe() + ")",
                         errorClockS(frame), failure.bad_input);
      if (!line.empty()) warn(line);
      return std::nullopt;
    }
  }

  // Inside the frame's recovery scope, before the renderer is rebuilt (by adoptBoard or
  // buildRenderer). The orbit starts again from the new scene's camera.
  struct SceneInUse {
    Scene scene;
    SceneSource source;
    std::size_t key_light;
    bool have_base_orbit;
    OrbitCamera base_orbit;
    glm::vec3 base_light;
  };
  SceneInUse swapScene(FreshScene fresh) {
    gpu_.renderer.reset();  // the old scene's GPU data goes before the new one's is made
    SceneInUse old{std::move(scene_), std::move(scene_source_),
                   key_light_,        have_base_orbit_,
                   base_orbit_,       base_light_};
    scene_ = std::move(fresh.scene);
    scene_source_ = std::move(fresh.source);
    pickKeyLight();
    have_base_orbit_ = false;
    return old;
  }
  // The new scene's renderer failed: the old scene comes back, the recovery that follows the
  // rethrown error rebuilds it, and the next SIGHUP may try the new one again.
  void restoreScene(SceneInUse old) {
    gpu_.renderer.reset();
    scene_ = std::move(old.scene);
    scene_source_ = std::move(old.source);
    key_light_ = old.key_light;
    have_base_orbit_ = old.have_base_orbit;
    base_orbit_ = old.base_orbit;
    base_light_ = old.base_light;
  }

  // SIGHUP, the board and the scene together; either may be absent (unchanged or refused).
  void adoptReload(std::int64_t frame, std::optional<FreshBoard> board,
                   std::optional<FreshScene> scene) {
    std::optional<SceneInUse> old;
    if (scene) old = swapScene(std::move(*scene));
    try {
      if (board) {
        adoptBoard(frame, std::move(*board));
      } else if (old) {
        buildRenderer();
      }
    } catch (...) {
      if (!old) throw;
      std::string why = "an exception that is not a std::exception";
      try {
        throw;
      } catch (const std::exception& e) {
        why = e.what();
      } catch (...) {
      }
      logError(KioskErrorKind::kScene, frame,
               "SIGHUP: scene " + scene_source_.describe() + ": " + why +
                   "; keeping the scene in use (" + old->source.describe() + ")");
      restoreScene(std::move(*old));
      throw;
    }
    if (old) {
      ++report_->scene_reloads;
      log("skinrender: frame " + std::to_string(frame) + ": SIGHUP: scene " +
          scene_source_.describe() + " loaded (" + std::to_string(scene_.objects.size()) +
          " objects)");
    }
  }

  // SIGHUP, second half, inside the frame's recovery scope: a GL error while the new renderer
  // is built brings the new board up on a fresh context.
  void adoptBoard(std::int64_t frame, FreshBoard fresh) {
    // The frame clock goes on from now at the new rate rather than jumping to frame / new_fps.
    clock_origin_s_ = frameClockS(frame);
    clock_origin_frame_ = frame;
    board_ = std::move(fresh.board);
    period_ = framePeriod();
    if (gpu_.display) gpu_.display->setTargetFps(board_.target_fps);
    openSwitch(std::move(fresh.source));
    for (const auto& w : fitBoard()) warn(w);
    buildRenderer();
    ++report_->reloads;
    log("skinrender: frame " + std::to_string(frame) + ": SIGHUP: re-read " + board_.source +
        ", preset " + preset_ + ", target " + std::to_string(board_.target_fps) + " fps");
  }

  // An error in a frame: everything on the context goes, a new one comes up. Returns false once
  // recovery has failed kConsecutiveLimit times in a row.
  bool recover(KioskErrorKind kind, std::int64_t frame, const std::string& why) {
    ++report_->recoveries;
    ++consecutive_failures_;
    logError(kind, frame,
             "frame " + std::to_string(frame) + ": " + why +
                 "; rebuilding the context and every GPU resource (recovery " +
                 std::to_string(report_->recoveries) + ")");
    constexpr int kConsecutiveLimit = 3;
    while (consecutive_failures_ <= kConsecutiveLimit) {
      std::string failure;
      try {
        if (h_.before_recovery) h_.before_recovery();
        bringUp(/*first=*/false);
        return true;
      } catch (const KmsMasterError& e) {
        // Another process took the display: rebuilding again cannot fix that; the unit's log
        // must tell it apart from a GPU fault.
        log(std::string("skinrender: ") + e.what());
        master_busy_ = true;
        return false;
      } catch (const std::exception& e) {
        failure = e.what();
      } catch (...) {
        failure = "an exception that is not a std::exception";
      }
      warn("recovery failed: " + failure);
      ++consecutive_failures_;
      std::this_thread::sleep_for(std::chrono::milliseconds(100 * consecutive_failures_));
    }
    log("skinrender: giving up after " + std::to_string(kConsecutiveLimit) +
        " failed recoveries in a row");
    return false;
  }

  // The read-back and the write; false only when the recovery after a GL error failed.
  bool dumpFrame(std::int64_t frame) {
    const std::string what = "frame " + std::to_string(frame) + ": dump: ";
    std::string gl_error;
    try {
      if (h_.before_dump) h_.before_dump(frame);
      const std::string w = dumper_->dump(frame, width_, height_, gpu_.renderer->finalImageRgba8());
      if (!w.empty()) {
        warn(w);
        ++report_->dump_warnings;
      }
      return true;
    } catch (const GlError& e) {
      gl_error = e.what();
    } catch (const std::bad_alloc&) {
      logError(KioskErrorKind::kDump, frame,
               what + "out of memory (std::bad_alloc); frame not dumped, rendering goes on");
      return true;
    } catch (const std::exception& e) {
      logError(KioskErrorKind::kDump, frame,
               what + e.what() + "; frame not dumped, rendering goes on");
      return true;
    } catch (...) {
      logError(KioskErrorKind::kDump, frame,
               what +
                   "an exception that is not a std::exception; frame not dumped, rendering "
                   "goes on");
      return true;
    }
    // After a GL error the context's state is unknown, as after one in the frame.
    return recover(KioskErrorKind::kDump, frame,
                   "dump: GL error: " + gl_error + ", frame not dumped");
  }

  // The renderer's objects go while their context is still current, then the context.
  void releaseGpu() {
    gpu_.renderer.reset();
    gpu_.display.reset();
  }

  bool stopRequested() const { return h_.stop && h_.stop->load(); }

  int loop() {
    start_ = Clock::now();
    auto deadline = start_;
    auto window_start = start_;
    double window_motion_start = 0.0;
    std::int64_t window_frames = 0;
    std::int64_t frame = 0;
    while (!stopRequested() && (o_.frames == 0 || frame < o_.frames)) {
      const auto frame_start = Clock::now();
      FrameStats stats;
      std::optional<FreshBoard> fresh;
      std::optional<FreshScene> fresh_scene;
      if (h_.reload && h_.reload->exchange(false)) {
        fresh = readFreshBoard(frame);
        // The scene the new board names, or (the board refused) the one the board in use names.
        fresh_scene = readFreshScene(frame, fresh ? fresh->board : board_);
      }
      // Whatever a frame throws is caught here: the loop must outlive any one bad frame. The frame
      // is tried again on the rebuilt context.
      std::optional<std::pair<KioskErrorKind, std::string>> failure;
      try {
        if (fresh || fresh_scene) adoptReload(frame, std::move(fresh), std::move(fresh_scene));
        pollSwitch(frame);
        if (h_.before_frame) h_.before_frame(frame);
        applyMotion(frame);
        stats = gpu_.renderer->renderFrame();
        if (const char* reset = graphicsResetStatus()) {
          throw GlError(std::string("glGetGraphicsResetStatus: ") + reset);
        }
        gpu_.display->present(*gpu_.renderer, width_, height_);
      } catch (const GlError& e) {
        failure.emplace(KioskErrorKind::kGl, std::string("GL error: ") + e.what());
      } catch (const KmsMasterError& e) {
        log(std::string("skinrender: frame ") + std::to_string(frame) + ": " + e.what());
        master_busy_ = true;
        failure.emplace(KioskErrorKind::kPlatform, e.what());
      } catch (const PlatformError& e) {
        failure.emplace(KioskErrorKind::kPlatform, e.what());
      } catch (const std::bad_alloc&) {
        failure.emplace(KioskErrorKind::kOther, "out of memory (std::bad_alloc)");
      } catch (const std::exception& e) {
        failure.emplace(KioskErrorKind::kOther, e.what());
      } catch (...) {
        failure.emplace(KioskErrorKind::kOther, "an exception that is not a std::exception");
      }
      if (failure) {
        // Not only after GL errors: where another exception left the frame's GPU state is not
        // known either, and a rebuild is what brings every kind back to a known one.
        if (master_busy_) return kKmsMasterBusyExitCode;
        if (!recover(failure->first, frame, failure->second)) {
          return master_busy_ ? kKmsMasterBusyExitCode : 1;
        }
        continue;
      }
      consecutive_failures_ = 0;
      // The frame's own cost: on a display, present() waits for the flip the pacing asks for,
      // and that wait is the refresh period, not the renderer's.
      const double work_ms = std::max(
          0.0, std::chrono::duration<double, std::milli>(Clock::now() - frame_start).count() -
                   gpu_.display->lastPresentWaitMs());
      // As kmscube does, the first frame (shader compilation, first use) is not timed.
      if (frame > 0) {
        total_.add(work_ms);
        window_.add(work_ms);
        const double interval_ms = gpu_.display->lastPresentIntervalMs();
        if (interval_ms > 0.0) present_interval_.add(interval_ms);
      }
      ++window_frames;
      report_->reused_frames += stats.light_map_reused;
      report_->lod_frames[static_cast<int>(stats.lod)]++;
      last_lod_ = stats.lod;
      if (h_.on_frame) h_.on_frame(frame, *gpu_.renderer, stats);
      const bool dump_this_frame = dumper_ && frame % o_.dump_every == 0;
      ++frame;
      report_->frames = frame;  // rendered, whatever becomes of its dump
      if (dump_this_frame && !dumpFrame(frame - 1)) return 1;

      const auto now = Clock::now();
      const double window_s = o_.frame_clock
                                  ? motionTimeS(frame) - window_motion_start
                                  : std::chrono::duration<double>(now - window_start).count();
      if (o_.status_every_s > 0.0 && window_s >= o_.status_every_s) {
        const double wall_s = std::chrono::duration<double>(now - window_start).count();
        log(statusLine(static_cast<double>(window_frames) / std::max(wall_s, 1e-9), window_));
        writeStats(static_cast<double>(window_frames) / std::max(wall_s, 1e-9), window_);
        window_.clear();
        window_frames = 0;
        window_start = now;
        window_motion_start = motionTimeS(frame);
      }
      if (o_.pace && !gpu_.display->paced()) {
        deadline += period_;
        if (deadline < now) deadline = now;  // late: drop the lost time rather than burst
        std::this_thread::sleep_until(deadline);
      }
    }
    report_->stopped = stopRequested();
    return 0;
  }

  std::string statusLine(double fps, const FrameTimeHistogram& h) const {
    const double reuse = report_->frames ? 100.0 * static_cast<double>(report_->reused_frames) /
                                               static_cast<double>(report_->frames)
                                         : 0.0;
    return "skinrender: kiosk: " + fixed(fps, 1) + " fps, frame p50 " +
           fixed(h.percentileMs(0.5), 1) + " ms p99 " + fixed(h.percentileMs(0.99), 1) +
           " ms, preset " + preset_ + ", LOD " + lodName(last_lod_) + ", reuse " + fixed(reuse, 0) +
           "%, recoveries " + std::to_string(report_->recoveries) + ", errors " +
           std::to_string(errorTotal()) + ", frames " + std::to_string(report_->frames);
  }

  std::int64_t errorTotal() const {
    std::int64_t total = 0;
    for (int k = 0; k < kKioskErrorKinds; ++k)
      total += errors_.count(static_cast<KioskErrorKind>(k));
    return total;
  }

  nlohmann::json errorCounts() const {
    nlohmann::json counts = nlohmann::json::object();
    for (int k = 0; k < kKioskErrorKinds; ++k) {
      const auto kind = static_cast<KioskErrorKind>(k);
      counts[kioskErrorKindName(kind)] = errors_.count(kind);
    }
    return counts;
  }

  void writeStats(double fps, const FrameTimeHistogram& window) {
    if (o_.stats_json.empty()) return;
    try {
      writeStatsFile(fps, window);
    } catch (const std::exception& e) {  // bad_alloc building the document: the next one may do
      logError(KioskErrorKind::kOther, report_->frames,
               std::string("--stats-json ") + o_.stats_json + ": " + e.what());
    }
  }

  // The run's GPIO outages: the totals of the switches a reload replaced plus the current one.
  SwitchFaultCounts gpioFaults() const {
    SwitchFaultCounts all = gpio_totals_;
    all.lost_now = false;
    if (quality_) {
      if (const SwitchFaultCounts* faults = quality_->switchFaults()) {
        all.outages += faults->outages;
        all.reopen_attempts += faults->reopen_attempts;
        all.reopens += faults->reopens;
        all.lost_now = faults->lost_now;
      }
    }
    return all;
  }
  nlohmann::json gpioFaultsJson() const {
    const SwitchFaultCounts all = gpioFaults();
    return {{"outages", all.outages},
            {"reopen_attempts", all.reopen_attempts},
            {"reopens", all.reopens},
            {"lost_now", all.lost_now}};
  }

  void writeStatsFile(double fps, const FrameTimeHistogram& window) {
    nlohmann::json stats = {
        {"board", board_.name},
        {"scene", scene_source_.describe()},
        {"scene_reloads", report_->scene_reloads},
        {"preset", preset_},
        {"output", o_.output},
        {"frames", report_->frames},
        {"uptime_s", std::chrono::duration<double>(Clock::now() - start_).count()},
        {"fps", fps},
        {"target_fps", board_.target_fps},
        {"frame_ms", {{"p50", window.percentileMs(0.5)}, {"p99", window.percentileMs(0.99)}}},
        {"frame_ms_total", {{"p50", total_.percentileMs(0.5)}, {"p99", total_.percentileMs(0.99)}}},
        // Between flips on a display (the pacing's result); empty headless.
        {"present_interval_ms",
         {{"p50", present_interval_.percentileMs(0.5)},
          {"p99", present_interval_.percentileMs(0.99)},
          {"count", present_interval_.count()}}},
        {"lod", lodName(last_lod_)},
        {"lod_frames",
         {{"near", report_->lod_frames[0]},
          {"medium", report_->lod_frames[1]},
          {"far", report_->lod_frames[2]}}},
        {"light_map_reused_frames", report_->reused_frames},
        {"recoveries", report_->recoveries},
        {"preset_changes", report_->preset_changes},
        {"reloads", report_->reloads},
        {"dumps",
         {{"written", dumper_ ? dumper_->written() : 0},
          {"failed", dumper_ ? dumper_->failed() : 0},
          {"evicted", dumper_ ? dumper_->evicted() : 0}}},
        {"errors", errorCounts()},
        {"gpio", gpioFaultsJson()},
        {"reset_notification",
         {{"active", gpu_.display && gpu_.display->context().resetNotification()},
          {"mechanism", gpu_.display ? gpu_.display->context().resetNotificationMechanism()
                                     : std::string("none: no context")}}},
        {"live_gl_objects", liveGlObjects()},
        {"resident_bytes", residentBytes()},
        {"gl_renderer", gpu_.caps.renderer},
        {"msaa_samples", gpu_.renderer ? gpu_.renderer->msaaSamples() : 0},
    };
    std::string error;
    if (!writeFileAtomically(o_.stats_json, stats.dump(2) + "\n", &error)) {
      if (!stats_warned_) warn("--stats-json " + error + " (warned once)");
      stats_warned_ = true;
    } else {
      stats_warned_ = false;
    }
  }

  void finish() {
    report_->p50_ms = total_.percentileMs(0.5);
    report_->p99_ms = total_.percentileMs(0.99);
    report_->preset = preset_;
    if (dumper_) {
      report_->dumps_written = dumper_->written();
      report_->dumps_failed = dumper_->failed();
      report_->dumps_evicted = dumper_->evicted();
    }
    for (int k = 0; k < kKioskErrorKinds; ++k) {
      report_->errors[k] = errors_.count(static_cast<KioskErrorKind>(k));
    }
    const SwitchFaultCounts gpio = gpioFaults();
    report_->gpio_outages = gpio.outages;
    report_->gpio_reopen_attempts = gpio.reopen_attempts;
    report_->gpio_reopens = gpio.reopens;
    const double wall_s = std::chrono::duration<double>(Clock::now() - start_).count();
    log(statusLine(static_cast<double>(report_->frames) / std::max(wall_s, 1e-9), total_) +
        (report_->stopped ? " (stopped by signal)" : " (frame limit)"));
    writeStats(static_cast<double>(report_->frames) / std::max(wall_s, 1e-9), total_);
    releaseGpu();
    quality_.reset();
  }

  const KioskOptions& o_;
  const KioskHooks& h_;
  KioskReport* report_;
  OutputChoice output_;
  BoardConfig board_;
  BoardConfig fitted_;
  std::string preset_;
  std::vector<PoseKey> poses_;
  std::unique_ptr<FrameDumper> dumper_;
  Scene scene_;
  SceneSource scene_source_;  // what scene_ was loaded from
  std::size_t key_light_ = 0;
  SimulatedClock switch_clock_;              // the --gpio-script's time: the frame clock
  std::optional<QualitySelection> quality_;  // emplaced by prepare()
  std::vector<std::string> attempts_;
  GpuState gpu_;
  int width_ = 0;  // of the frames the renderer makes
  int height_ = 0;
  bool have_base_orbit_ = false;
  OrbitCamera base_orbit_;
  glm::vec3 base_light_{0.0f, 0.0f, 1.0f};
  glm::vec3 last_light_{0.0f};
  Clock::time_point start_ = Clock::now();
  Clock::duration period_{};     // of the board's target_fps
  double clock_origin_s_ = 0.0;  // frameClockS() at clock_origin_frame_
  std::int64_t clock_origin_frame_ = 0;
  FrameTimeHistogram total_;
  FrameTimeHistogram window_;
  FrameTimeHistogram present_interval_;  // display only: time between presented frames
  bool master_busy_ = false;             // another process holds DRM master: exit 3
  LodLevel last_lod_ = LodLevel::kNear;
  int consecutive_failures_ = 0;
  bool stats_warned_ = false;
  KioskErrorLog errors_;
  SwitchFaultCounts gpio_totals_;  // of the switches replaced by reloads
};

}  // namespace

int runKioskLoop(const KioskOptions& options, const KioskHooks& hooks, KioskReport* report) {
  *report = KioskReport();
  KioskLoop loop(options, hooks, report);
  return loop.run();
}

}  // namespace skin
