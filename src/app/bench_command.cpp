#include "app/bench_command.hpp"

#include "app/program_cache_option.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <utility>
#include <vector>

#include "app/cli_common.hpp"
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

// The JSON the plot is drawn from: --json's file, or FILE.json beside --plot FILE.png.
std::string plotJsonPath(const BenchCommandOptions& options) {
  if (!options.json.empty()) return options.json;
  const std::string json = std::filesystem::path(options.plot).replace_extension(".json").string();
  return json == options.plot ? options.plot + ".json" : json;  // --plot x.json: not over itself
}

std::string plotSvgPath(const std::string& png) {
  return std::filesystem::path(png).replace_extension(".svg").string();
}

OutputFiles outputFilesOf(const BenchCommandOptions& options) {
  OutputFiles files = {{"--csv", options.csv}, {"--json", options.json}, {"--plot", options.plot}};
  if (!options.plot.empty()) {
    files.emplace_back("--plot", plotJsonPath(options));
    files.emplace_back("--plot", plotSvgPath(options.plot));
  }
  return files;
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

// scripts/plot_bench.py: beside the executable's folder (a build folder inside the source tree,
// or an install's share/skin-es), else in the source tree this file was compiled from.
std::string findPlotScript() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    candidates.push_back(exe.parent_path().parent_path() / "scripts" / "plot_bench.py");
    candidates.push_back(exe.parent_path().parent_path() / "share" / "skin-es" / "plot_bench.py");
  }
  // __FILE__ is src/app/bench_command.cpp, as the build named it (CMake passes full paths).
  candidates.push_back(fs::path(__FILE__).parent_path().parent_path().parent_path() / "scripts" /
                       "plot_bench.py");
  for (const fs::path& p : candidates) {
    if (fs::is_regular_file(p, error)) return p.string();
  }
  return {};
}

// Runs `argv` and returns its exit status; -1 when it could not start (errno in *spawn_error).
int runProgram(const std::vector<std::string>& argv, bool quiet, int* spawn_error) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) {
    *spawn_error = started;
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The picture is drawn by matplotlib (scripts/plot_bench.py). It is a convenience: when Python,
// matplotlib or the script is missing, or the script fails, one line says how to draw it by hand
// and the bench still succeeds.
void drawPlot(const std::string& json, const std::string& png) {
  const std::string by_hand =
      "python3 scripts/plot_bench.py " + json + " " + png + " (needs python3-matplotlib)";
  const std::string script = findPlotScript();
  if (script.empty()) {
    std::cerr << "skinrender: --plot: scripts/plot_bench.py not found; draw the picture with "
              << by_hand << "\n";
    return;
  }
  // Debian's python3 has python3-matplotlib; a python3 earlier on PATH (pyenv, venv) may not.
  const std::string python = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  int spawn_error = 0;
  if (runProgram({python, "-c", "import matplotlib"}, /*quiet=*/true, &spawn_error) != 0) {
    std::cerr << "skinrender: --plot: " << python
              << (spawn_error ? std::string(": ") + std::strerror(spawn_error)
                              : std::string(" has no matplotlib"))
              << "; draw the picture with " << by_hand << "\n";
    return;
  }
  const int status = runProgram({python, script, json, png}, /*quiet=*/false, &spawn_error);
  if (status != 0) {
    std::cerr << "skinrender: --plot: " << script << " exited with " << status
              << "; the JSON is in " << json << "\n";
    return;
  }
  std::cerr << "skinrender: wrote " << png << " and " << plotSvgPath(png) << "\n";
}

void writeOutputs(const BenchCommandOptions& options, const BenchReport& report) {
  if (!options.csv.empty()) writeText("--csv", options.csv, benchCsv(report));
  if (!options.json.empty()) writeText("--json", options.json, benchJson(report));
  if (!options.plot.empty()) {
    const std::string json = plotJsonPath(options);
    if (options.json.empty()) writeText("--plot", json, benchJson(report));
    drawPlot(json, options.plot);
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
  addProgramCacheOption(command, ProgramCacheDefault::kOff);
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
  command.add_flag("--no-temporal{false}", o->bench.temporal,
                   "Leave out the temporal-stability section (a slow orbit and a slow key-light "
                   "turn per preset and plain, against 4x finer light and shadow maps)");
  command.add_flag("--temporal-only", o->bench.temporal_only,
                   "Only the temporal-stability section, no sweep");
  command.add_option("--csv", o->csv, "Write one row per configuration as CSV");
  command.add_option("--json", o->json,
                     "Write the run as JSON: GL_RENDERER, options, every row with per-pass "
                     "medians, the fetch-rate ratios and the Pareto front");
  command.add_option("--plot", o->plot,
                     "Draw the trade picture (frame time vs red scattering error with the Pareto "
                     "front, and vs PSNR) as FILE.png and FILE.svg with scripts/plot_bench.py "
                     "(matplotlib); its JSON is --json's file, else FILE.json");
}

int runBenchCommand(const BenchCommandOptions& options) {
  return reportFailures([&] { return benchCommand(options); });
}

}  // namespace skin
