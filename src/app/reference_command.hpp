// `skinrender reference`: the CPU ground truth of a scene (src/reference/) as an sRGB PNG, and
// the error of another image against it over the head's pixels.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "reference/reference_renderer.hpp"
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
  double spacing_mm = 0.0;    // 0: the reference's default
  std::string compare;        // a PNG of the same size to measure against the reference
  bool no_scatter = false;    // the profile as a delta (ReferenceOptions::scatter = false)
  bool diffuse_only = false;  // no specular (ReferenceOptions::diffuse_only)
  // --visibility gpu: the shadow-casting light's visibility from the GPU's own shadow map (the
  // board's preset decides its size and hair shadows), read back from one frame on a headless
  // context, instead of ray casting: the reference the bench's scattering error uses.
  bool gpu_visibility = false;
  std::string board = "generic-mesa";  // --board, for --visibility gpu
  std::string quality;                 // --quality, for --visibility gpu; empty: the default
};

// The reference's options for these command-line options, the scene's visibility ray-cast.
ReferenceOptions referenceOptionsFor(const ReferenceCommandOptions& options);

void addReferenceOptions(CLI::App& command, ReferenceCommandOptions* options);
// Returns the process exit code: 0, or 2 for bad input (a file that cannot be read or
// written, sizes that disagree), after one line on stderr.
int runReferenceCommand(const ReferenceCommandOptions& options);

}  // namespace skin
