// `skinrender reference`: the CPU ground truth of a scene (src/reference/) as an sRGB PNG, and
// the error of another image against it over the head's pixels.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "setup/settings_resolver.hpp"

namespace skin {

constexpr ImageSize kDefaultReferenceSize{800, 480};

struct ReferenceCommandOptions {
  std::string scene_path;         // empty: the built-in default head
  std::string sidecar;            // glTF side-car (roles, external maps)
  std::optional<ImageSize> size;  // unset: kDefaultReferenceSize
  std::string out = "reference.png";
  std::string cache_dir;  // empty: $XDG_CACHE_HOME/skin-es
  bool no_cache = false;
  double spacing_mm = 0.0;  // 0: the reference's default
  std::string compare;      // a PNG of the same size to measure against the reference
};

void addReferenceOptions(CLI::App& command, ReferenceCommandOptions* options);
// Returns the process exit code: 0, or 2 for bad input (a file that cannot be read or
// written, sizes that disagree), after one line on stderr.
int runReferenceCommand(const ReferenceCommandOptions& options);

}  // namespace skin
