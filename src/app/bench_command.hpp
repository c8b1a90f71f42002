// `skinrender bench`: the speed/accuracy sweep (src/bench/) on a headless context, with a
// progress bar on stderr, the summary on stdout, and CSV, JSON and the trade picture (PNG and
// SVG by scripts/plot_bench.py with matplotlib) on request.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "bench/bench_sweep.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {

struct BenchCommandOptions {
  SetupRequest setup;      // the board and the platform; the sweep picks presets and settings
  std::string scene_path;  // empty: the built-in head
  std::string sidecar;
  std::optional<ImageSize> size;  // unset: the board's output (quick: 200x120)
  BenchOptions bench;
  std::string csv;
  std::string json;
  std::string plot;
};

void addBenchOptions(CLI::App& command, BenchCommandOptions* options);
// Returns the process exit code: 0, 1 (GL/platform failure), 2 (bad input).
int runBenchCommand(const BenchCommandOptions& options);

}  // namespace skin
