// `skinrender bench`: the speed/accuracy sweep (bench_sweep.hpp) on a headless context, with a
// progress bar on stderr, a table on stdout, and CSV, JSON and a PNG trade picture on request.
#pragma once

#include <iosfwd>
#include <string>

#include <CLI/CLI.hpp>

#include "bench/bench_sweep.hpp"
#include "platform/gl_context.hpp"

namespace skin {

struct BenchCommandOptions {
  PlatformChoice platform = PlatformChoice::kAuto;
  std::string board = "generic-mesa";
  std::string scene_path;  // empty: the built-in head
  std::string sidecar;
  BenchOptions bench;
  std::string csv;
  std::string json;
  std::string plot;
};

void addBenchOptions(CLI::App& command, BenchCommandOptions* options);
// Returns the process exit code: 0, 1 (GL/platform failure), 2 (bad input).
int runBenchCommand(const BenchCommandOptions& options);

// The report as the terminal table, CSV and JSON (also used by tests).
void printBenchTable(std::ostream& out, const BenchReport& report);
std::string benchCsv(const BenchReport& report);
std::string benchJson(const BenchReport& report);

}  // namespace skin
