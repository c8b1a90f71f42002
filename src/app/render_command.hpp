// `skinrender render`: options, and running them.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "gl_context.hpp"
#include "render/render_settings.hpp"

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
};

void addRenderOptions(CLI::App& command, RenderOptions* options);
// Returns the process exit code: 0, 1 (GL/platform failure), 2 (bad input).
int runRender(const RenderOptions& options);

}  // namespace skin
