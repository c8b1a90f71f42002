#include "app/kiosk_command.hpp"

#include "app/cli_common.hpp"
#include "app/program_cache_option.hpp"

#include <cstdlib>

#include "kiosk/kiosk_signals.hpp"

namespace skin {

void addKioskOptions(CLI::App& command, KioskOptions* o) {
  addBoardOption(command, &o->board);
  command.add_option("--quality", o->quality,
                     "Quality preset; overrides the GPIO quality switch. Default: the switch "
                     "position, else the board's default");
  command
      .add_option("--output", o->output,
                  "headless (offscreen; see --dump-every) or kms[:CONNECTOR[@WxH]] (DRM/KMS "
                  "display, e.g. kms:HDMI-A-1@1920x1080; default: first connected, preferred "
                  "mode)")
      ->default_str("headless");
  addPlatformOption(command, &o->platform);
  // Over the board file's scene, sidecar and asset_roots (board_configs/README.md); the
  // --asset-root folders add to the board's.
  addSceneOptions(command, &o->scene_path, &o->sidecar);
  addSizeOption(command, &o->size,
                "headless: the board's output size (generic-mesa: 800x480); --output kms: the "
                "display mode's size, and --size is refused");
  addMsaaOption(command, &o->msaa_samples);
  command
      .add_option_function<std::vector<std::string>>(
          "--dump-every",
          [o](const std::vector<std::string>& v) {
            char* end = nullptr;
            const long n = std::strtol(v[0].c_str(), &end, 10);
            if (v.size() != 2 || *end != '\0' || n < 1 || n > 1000000 || v[1].empty()) {
              throw CLI::ValidationError("--dump-every", "expects N (1..1000000) and DIR");
            }
            o->dump_every = static_cast<int>(n);
            o->dump_dir = v[1];
          },
          "Every N frames write the frame to DIR as frame-<n>.png (temporary file + rename)")
      ->expected(2)
      ->type_name("N DIR");
  command.add_option("--keep", o->keep, "Dumped frames to keep (older ones are deleted)")
      ->check(CLI::Range(1, 1000000))
      ->default_str("10");
  command.add_option("--frames", o->frames, "Frames to render, 0 = until SIGINT/SIGTERM")
      ->check(CLI::Range(static_cast<std::int64_t>(0), static_cast<std::int64_t>(1) << 50))
      ->default_str("0");
  command
      .add_option("--orbit-speed", o->orbit_speed_deg_s,
                  "Camera orbit around the head, degrees per second")
      ->check(CLI::Range(-360.0, 360.0))
      ->default_str("3");
  command
      .add_option("--light-speed", o->light_speed_deg_s,
                  "Key light rotation around the vertical axis, degrees per second")
      ->check(CLI::Range(-360.0, 360.0))
      ->default_str("0");
  command.add_option("--pose-script", o->pose_script,
                     "Camera/light keys instead of the orbit: lines '<time_s> <orbit_deg> "
                     "<elevation_deg> <distance_m> <light_azimuth_deg> <light_elevation_deg>', "
                     "interpolated linearly, repeating after the last key");
  command.add_option("--stats-json", o->stats_json,
                     "Write fps, frame-time percentiles, preset, LOD, reuse and recoveries here "
                     "at every status line (temporary file + rename)");
  command.add_option("--status-every", o->status_every_s, "Seconds between status lines (0: none)")
      ->check(CLI::Range(0.0, 86400.0))
      ->default_str("5");
  command.add_option("--gpio-script", o->gpio_script,
                     "Drive the quality switch from a script of timed edges (see `render "
                     "--gpio-script`); frame n is at n*1000/target_fps ms");
  command.add_flag("--no-pacing{false}", o->pace,
                   "Headless: render as fast as possible instead of sleeping to target_fps");
  command
      .add_option("--display-timeout", o->display_timeout_s,
                  "--output kms: seconds to wait for a DRM device and a connected display "
                  "(0 = forever, as the systemd unit runs it)")
      ->check(CLI::Range(0.0, 1e9))
      ->default_str("5");
  addProgramCacheOption(command, ProgramCacheDefault::kUserCacheFolder);
}

int runKioskCommand(const KioskOptions& options) {
  if (options.dump_every < 0 || (options.dump_every > 0 && options.dump_dir.empty())) {
    std::cerr << "skinrender: --dump-every: N must be >= 1 and DIR given\n";
    return 2;
  }
  KioskSignalHandlers handlers;
  KioskHooks hooks;
  hooks.stop = &kioskSignals().stop;
  hooks.reload = &kioskSignals().reload;
  KioskReport report;
  // The loop answers its own errors; what could still escape it becomes one line, not
  // std::terminate.
  return reportFailures([&] { return runKioskLoop(options, hooks, &report); });
}

}  // namespace skin
