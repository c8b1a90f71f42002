#include "app/bench_command.hpp"

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <utility>
#include <vector>

#include "app/cli_common.hpp"
#include "bench/bench_plot.hpp"
#include "bench/bench_report.hpp"

namespace skin {
namespace {

// A bar on a terminal (rewritten in place); one line per configuration in a log.
class ProgressBar {
 public:
  ProgressBar() : tty_(isatty(STDERR_FILENO) != 0) {}
  void update(int index, int total, const BenchConfig& config, const BenchRow* row) {
    const int done = index + (row ? 1 : 0);
    const int width = 24;
    const int filled = total ? done * width / total : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::string line =
        "[" + bar + "] " + std::to_string(done) + "/" + std::to_string(total) + " " + config.label;
    if (row) {
      line += row->ok() ? ": " + formatNumber(row->frame_ms, 2) + " ms, PSNR " +
                              formatNumber(row->errors.psnr_db, 2) + " dB"
                        : ": failed";
    } else {
      line += " ...";
    }
    if (tty_) {
      std::cerr << "\r\033[K" << line << std::flush;
      if (row && done == total) std::cerr << "\n";
    } else if (row) {
      std::cerr << "skinrender: bench " << line << "\n";
    }
  }
  void message(const std::string& text) {
    if (tty_) std::cerr << "\r\033[K";
    std::cerr << "skinrender: " << text << "\n";
  }

 private:
  bool tty_;
};

using OutputFiles = std::vector<std::pair<const char*, std::string>>;  // option, path

OutputFiles outputFilesOf(const BenchCommandOptions& options) {
  return {{"--csv", options.csv}, {"--json", options.json}, {"--plot", options.plot}};
}

// Fails on unwritable outputs before the sweep, not after it.
void checkOutputsWritable(const OutputFiles& files) {
  for (const auto& [option, path] : files) {
    if (path.empty()) continue;
    const bool existed = std::filesystem::exists(path);
    const bool writable = static_cast<bool>(std::ofstream(path, std::ios::app));
    if (!existed) std::filesystem::remove(path);
    if (!writable) throw BadOption(std::string(option) + " " + path + ": cannot write");
  }
}

void writeText(const std::string& option, const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw BadOption(option + " " + path + ": cannot write");
}

void writeOutputs(const BenchCommandOptions& options, const BenchReport& report) {
  if (!options.csv.empty()) writeText("--csv", options.csv, benchCsv(report));
  if (!options.json.empty()) writeText("--json", options.json, benchJson(report));
  if (!options.plot.empty()) {
    try {
      writeBenchPlot(options.plot, report);
    } catch (const std::runtime_error& e) {
      throw BadOption(std::string("--plot: ") + e.what());
    }
  }
}

BenchReport sweepWithProgress(const GlCapabilities& caps, const Scene& scene,
                              const BoardConfig& board, const BenchOptions& options) {
  ProgressBar progress;
  BenchCallbacks callbacks;
  callbacks.on_config = [&](int i, int n, const BenchConfig& c, const BenchRow* row) {
    progress.update(i, n, c, row);
  };
  callbacks.on_message = [&](const std::string& m) { progress.message(m); };
  return runBench(caps, scene, board, options, callbacks);
}

int benchCommand(const BenchCommandOptions& options) {
  BoardSetup setup = resolveBeforeContext(options.setup);
  const Scene scene = loadSceneOrDefault(options.scene_path, options.sidecar);
  const HeadlessContext gl = openHeadlessContext(setup.platform, /*verbose=*/false);
  printWarnings(fitBoardToContext(&setup.board, gl.caps));
  if (const std::optional<int> msaa = options.setup.overrides.msaa_samples) {
    // --msaa replaces the board's sample count in every configuration of the sweep.
    RenderSettings asked;
    asked.msaa_samples = *msaa;
    printWarnings(fitSettingsToContext(&asked, gl.caps));
    setup.board.msaa_samples = asked.msaa_samples;
  }
  checkOutputsWritable(outputFilesOf(options));

  BenchOptions bench = options.bench;
  if (options.size) {
    bench.width = options.size->width;
    bench.height = options.size->height;
  }
  BenchReport report = sweepWithProgress(gl.caps, scene, setup.board, bench);
  report.platform = gl.context->platformName();
  printBenchSummary(std::cout, report);
  writeOutputs(options, report);
  return 0;
}

}  // namespace

void addBenchOptions(CLI::App& command, BenchCommandOptions* o) {
  addPlatformOption(command, &o->setup.platform);
  addBoardOption(command, &o->setup.board);
  addSceneOptions(command, &o->scene_path, &o->sidecar);
  command.add_flag("--quick", o->bench.quick,
                   "CI size: presets, baselines and a few one-factor rows at 200x120, 3 frames");
  command.add_option("--frames", o->bench.frames, "Measured frames per configuration")
      ->check(CLI::Range(1, 10000))
      ->default_str("10 (quick: 3)");
  command.add_option("--warmup", o->bench.warmup, "Frames rendered and dropped before measuring")
      ->check(CLI::Range(0, 1000))
      ->default_str("2 (quick: 1)");
  addSizeOption(command, &o->size,
                "the board's output (quick: 200x120); the reference is rendered at the same size");
  addMsaaOption(command, &o->setup.overrides.msaa_samples);
  command
      .add_option("--spacing-mm", o->bench.reference_spacing_mm,
                  "Reference surface sample spacing in mm")
      ->check(CLI::Range(0.01, 50.0))
      ->default_str("0.3 (quick: 1)");
  command.add_option("--cache-dir", o->bench.cache_dir, "Reference result cache folder");
  command.add_flag("--no-cache{false}", o->bench.use_cache, "Do not use the reference cache");
  command.add_option("--csv", o->csv, "Write one row per configuration as CSV");
  command.add_option("--json", o->json,
                     "Write the run as JSON: GL_RENDERER, options, every row with per-pass "
                     "medians, the fetch-rate ratios and the Pareto front");
  command.add_option("--plot", o->plot,
                     "Write the trade picture (frame time vs PSNR, Pareto front) as PNG");
}

int runBenchCommand(const BenchCommandOptions& options) {
  return reportFailures([&] { return benchCommand(options); });
}

}  // namespace skin
