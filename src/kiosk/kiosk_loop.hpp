// The kiosk's frame loop: board + preset + motion -> frames, paced to the board's frame rate,
// surviving GL errors and context loss by rebuilding the context and every GPU resource.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "base/atomic_file.hpp"
#include "kiosk/kiosk_stats.hpp"
#include "platform/gl_context.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {

struct KioskOptions {
  std::string board = "generic-mesa";      // shipped name or file; re-read on SIGHUP
  std::string quality;                     // preset; overrides the quality switch
  std::string output = "headless";         // headless | kms[:CONNECTOR[@WxH]]
  std::optional<PlatformChoice> platform;  // headless; unset: the board's egl_platform
  std::optional<int> msaa_samples;         // --msaa; unset: the board's msaa_samples
  int dump_every = 0;                      // 0: no dumps
  std::string dump_dir;
  int keep = 10;
  std::int64_t frames = 0;  // 0: until a signal
  double orbit_speed_deg_s = 3.0;
  double light_speed_deg_s = 0.0;
  std::string pose_script;
  std::string stats_json;
  double status_every_s = 5.0;
  std::string gpio_script;
  bool pace = true;  // headless: sleep to the board's target_fps
  // --output kms: how long to wait for a DRM device and a connected display; 0 = forever (the
  // systemd unit's choice: a TV switched on late must not leave the kiosk dead).
  double display_timeout_s = 5.0;
  // Motion, the scripted switch and the status period run on frame time (frame n at
  // n / target_fps s) instead of the wall clock: reproducible runs (tests, soaks).
  bool frame_clock = false;
  // The scene: --scene (with its --sidecar) wins over the board file's scene, which wins over
  // the built-in head (made with `head`). Loaded as `render --scene` loads a file
  // (loadSceneOrDefault), with the board's asset_roots added to the loader's.
  std::string scene_path;
  std::string sidecar;  // --sidecar: for --scene, else for the board's scene
  DefaultHeadOptions head;
  // --size: the headless frames' size; unset, the board's output size. With --output kms the
  // frames are the display mode's size, and --size is refused.
  std::optional<ImageSize> size;
};

struct KioskHooks {
  std::function<void(const std::string&)> log;  // status and warning lines; default std::cerr
  // After each rendered frame (tests: leak and NaN checks).
  std::function<void(std::int64_t frame, const Renderer&, const FrameStats&)> on_frame;
  // Before each frame, inside the recovery scope (tests: fault injection by throwing GlError).
  std::function<void(std::int64_t frame)> before_frame;
  const std::atomic<bool>* stop = nullptr;  // set: finish the frame and leave
  std::atomic<bool>* reload = nullptr;      // set: re-read the board at the frame boundary
  // Fault injection for tests. Inside the dump's scope, before the read-back (throw GlError as a
  // failed glReadPixels would):
  std::function<void(std::int64_t frame)> before_dump;
  WriteCall dump_write;  // replaces write(2) for dumps (a disk that fills up)
  // Inside a SIGHUP reload, after the file was read and before the board in use is touched
  // (throw std::bad_alloc as a reload that ran out of memory would):
  std::function<void(std::int64_t frame)> before_reload;
  // At each bring-up during recovery, before the new context (throw PlatformError: a recovery
  // that fails).
  std::function<void()> before_recovery;
};

struct KioskReport {
  std::int64_t frames = 0;
  int recoveries = 0;
  int dump_warnings = 0;
  std::int64_t dumps_written = 0;
  std::int64_t dumps_failed = 0;
  std::int64_t dumps_evicted = 0;  // removed early to make room after a failed write
  // What the loop caught, indexed by KioskErrorKind (kiosk_stats.hpp); it went on after each.
  std::int64_t errors[kKioskErrorKinds] = {};
  std::int64_t reused_frames = 0;
  std::int64_t lod_frames[3] = {0, 0, 0};
  int preset_changes = 0;
  int reloads = 0;
  // SIGHUPs that found the scene's path or file changed and swapped the new scene in (a scene
  // that fails to load is counted under errors[kScene] instead, and the old one stays).
  int scene_reloads = 0;
  // The quality switch's GPIO outages over the whole run (a reload re-opens the switch; its
  // counts are carried over).
  int gpio_outages = 0;
  int gpio_reopen_attempts = 0;
  int gpio_reopens = 0;
  bool stopped = false;  // by the stop flag (a signal), not the frame limit
  double p50_ms = 0.0;   // whole run, first frame left out (shader compilation)
  double p99_ms = 0.0;
  std::string preset;
};

// Returns the exit code: 0 (stopped or frame limit reached), 1 (GL/platform failure that
// recovery could not fix), 2 (bad input, including no DRM device or display for --output kms
// within display_timeout_s), kKmsMasterBusyExitCode (3: another process holds DRM master). Once the
// loop runs, whatever a frame, a dump or a reload throws is counted in KioskReport::errors and
// the stats file, logged at most once per kind per minute, and the loop goes on; an error in a
// frame (or a dump's GL error) rebuilds the context and every GPU resource first, and only
// recovery failing three times in a row ends the run with 1.
int runKioskLoop(const KioskOptions& options, const KioskHooks& hooks, KioskReport* report);

}  // namespace skin
