// `skinrender render`: options, and running them.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "config/render_settings.hpp"
#include "platform/gl_context.hpp"

namespace skin {

struct RenderOptions {
  PlatformChoice platform = PlatformChoice::kAuto;
  RenderSettings settings;
  std::string scene_path;  // empty: the built-in default head
  int frames = 1;
  std::string out = "skinrender.png";
  std::string dump_dir;
  std::string stats_json;
  bool verbose = false;
  std::string board = "generic-mesa";  // shipped name or a board file
  std::string quality;                 // preset name; overrides the quality switch
  std::string gpio_script;             // scripted quality switch (see scripted_line_source.hpp)
  std::string sidecar;                 // glTF side-car file (roles, external maps)
  // Options given on the command line: they win over the board file and the preset.
  std::set<std::string> explicit_options;
  // Camera and light (issue: culling and LOD); unset values keep the scene's.
  double camera_distance_m = 0.0;
  double camera_orbit_deg = 0.0;
  double camera_elevation_deg = 0.0;
  bool camera_look_away = false;
  double orbit_speed_deg = 0.0;   // per frame
  std::vector<double> light_dir;  // towards the key light
};

// Records which options the user gave, after parsing.
void noteExplicitOptions(const CLI::App& command, RenderOptions* options);

void addRenderOptions(CLI::App& command, RenderOptions* options);
// Returns the process exit code: 0, 1 (GL/platform failure), 2 (bad input).
int runRender(const RenderOptions& options);

}  // namespace skin
