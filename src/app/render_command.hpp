// `skinrender render`: options, and running them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "setup/settings_resolver.hpp"

namespace skin {

struct RenderOptions {
  SetupRequest setup;      // board, quality, GPIO script, platform and the settings overrides
  std::string scene_path;  // empty: the built-in default head
  std::string sidecar;     // glTF side-car file (roles, external maps)
  int frames = 1;
  std::string out = "skinrender.png";
  std::string dump_dir;
  std::string stats_json;
  bool verbose = false;
  // Camera and light; unset values keep the scene's.
  std::optional<double> camera_distance_m;
  std::optional<double> camera_orbit_deg;
  std::optional<double> camera_elevation_deg;
  bool camera_look_away = false;
  // As in the kiosk; frame n of the run is n / the board's frame rate (frameRateHzOf) seconds in.
  double orbit_speed_deg_s = 0.0;
  std::vector<double> light_dir;  // towards the key light
};

void addRenderOptions(CLI::App& command, RenderOptions* options);
// Returns the process exit code: 0, 1 (GL/platform failure), 2 (bad input).
int runRender(const RenderOptions& options);

}  // namespace skin
