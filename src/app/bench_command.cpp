#include "app/bench_command.hpp"

#include "app/cli_common.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "bench/bench_plot.hpp"
#include "config/board_catalog.hpp"
#include "gl/gl.hpp"
#include "scene/default_head.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/input_error.hpp"

namespace skin {
namespace {

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string joinRatios(const std::vector<double>& values, const char* separator) {
  std::string s;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) s += separator;
    s += fixed(values[i], 2);
  }
  return s;
}

double passMs(const BenchRow& row, const std::string& name) {
  for (const PassMedian& p : row.passes) {
    if (p.pass == name) return p.ms;
  }
  return std::nan("");
}

double blurTotalMs(const BenchRow& row) {
  double total = 0;
  for (const PassMedian& p : row.passes) {
    if (p.pass.rfind("blur#", 0) == 0) total += p.ms;
  }
  return total;
}

void writeText(const std::string& option, const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw BadOption(option + " " + path + ": cannot write");
}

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
      line += row->ok() ? ": " + fixed(row->frame_ms, 2) + " ms, PSNR " +
                              fixed(row->errors.psnr_db, 2) + " dB"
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

}  // namespace

void addBenchOptions(CLI::App& command, BenchCommandOptions* o) {
  addPlatformOption(command, &o->platform);
  command
      .add_option("--board", o->board,
                  "Board config: a shipped board name (see `skinrender boards`) or a JSON file")
      ->default_str("generic-mesa");
  command.add_option("--scene", o->scene_path,
                     "glTF 2.0 file (.gltf/.glb) instead of the built-in head");
  command.add_option("--sidecar", o->sidecar, "Side-car JSON for --scene");
  command.add_flag("--quick", o->bench.quick,
                   "CI size: presets, baselines and a few one-factor rows at 200x120, 3 frames");
  command.add_option("--frames", o->bench.frames, "Measured frames per configuration")
      ->check(CLI::Range(1, 10000))
      ->default_str("10 (quick: 3)");
  command.add_option("--warmup", o->bench.warmup, "Frames rendered and dropped before measuring")
      ->check(CLI::Range(0, 1000))
      ->default_str("2 (quick: 1)");
  command
      .add_option_function<std::string>(
          "--size",
          [o](const std::string& text) { parseSize(text, &o->bench.width, &o->bench.height); },
          "Image size WIDTHxHEIGHT (the reference is rendered at the same size)")
      ->check(sizeValidator())
      ->default_str("the board's output (quick: 200x120)");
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

void printBenchTable(std::ostream& out, const BenchReport& report) {
  char line[512];
  const std::string ratio = "x_" + report.anchor;
  std::snprintf(line, sizeof(line),
                "%-14s %-14s %5s %-7s %2s %4s %9s %7s %7s %6s %4s %6s %8s %6s %s\n", "config",
                "axis", "lmap", "format", "K", "taps", "frame_ms", ratio.substr(0, 7).c_str(),
                "PSNR_dB", "RMSE", "max", "SSIM", "copy_ms", "fetch", "front");
  out << line;
  for (const BenchRow& r : report.rows) {
    if (!r.ok()) {
      std::snprintf(line, sizeof(line), "%-14s %-14s failed: %s\n", r.config.label.c_str(),
                    r.config.axis.c_str(), r.error.c_str());
      out << line;
      continue;
    }
    std::snprintf(
        line, sizeof(line), "%-14s %-14s %5d %-7s %2d %4d %9s %7s %7s %6s %4s %6s %8s %6s %s\n",
        r.config.label.c_str(), r.config.axis.c_str(), r.light_map_size, r.light_map_format.c_str(),
        r.blur_passes, r.taps_per_pass, fixed(r.frame_ms, 2).c_str(),
        fixed(r.time_ratio, 3).c_str(), fixed(r.errors.psnr_db, 2).c_str(),
        fixed(r.errors.rmse, 2).c_str(), fixed(r.errors.max_abs_error, 0).c_str(),
        fixed(r.errors.ssim, 4).c_str(), fixed(r.copy_ms, 3).c_str(),
        fixed(medianOf(r.fetch_ratios), 2).c_str(), r.on_front ? "*" : "");
    out << line;
  }
}

std::string benchCsv(const BenchReport& report) {
  std::ostringstream out;
  out << "config,axis,technique,light_map_size,light_map_format,blur_passes,taps_per_pass,"
         "frame_ms,cpu_ms,time_ratio_vs_"
      << report.anchor
      << ",psnr_db,rmse,max_abs_error,ssim,head_pixels,shadow_ms,irradiance_ms,blur_ms,"
         "final_ms,copy_ms,copy_cpu_finish_ms,covered_fraction,fetch_ratios,render_target_bytes,on_"
         "front,error\n";
  for (const BenchRow& r : report.rows) {
    std::string error = r.error;
    for (char& c : error) {
      if (c == '"') c = '\'';
    }
    out << '"' << r.config.label << "\"," << r.config.axis << ','
        << techniqueName(r.config.settings.technique) << ',' << r.light_map_size << ','
        << r.light_map_format << ',' << r.blur_passes << ',' << r.taps_per_pass << ','
        << fixed(r.frame_ms, 4) << ',' << fixed(r.cpu_ms, 4) << ',' << fixed(r.time_ratio, 4) << ','
        << fixed(r.errors.psnr_db, 4) << ',' << fixed(r.errors.rmse, 4) << ','
        << fixed(r.errors.max_abs_error, 0) << ',' << fixed(r.errors.ssim, 5) << ','
        << r.errors.pixels << ',' << fixed(passMs(r, "shadow"), 4) << ','
        << fixed(passMs(r, "irradiance"), 4) << ',' << fixed(blurTotalMs(r), 4) << ','
        << fixed(passMs(r, "final"), 4) << ',' << fixed(r.copy_ms, 4) << ','
        << fixed(r.copy_cpu_ms, 4) << ',' << fixed(r.covered_fraction, 4) << ",\""
        << joinRatios(r.fetch_ratios, ";") << "\"," << r.render_target_bytes << ','
        << (r.on_front ? 1 : 0) << ",\"" << error << "\"\n";
  }
  return out.str();
}

std::string benchJson(const BenchReport& report) {
  auto num = [](double v) -> nlohmann::json {
    if (std::isnan(v)) return nullptr;
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return v;
  };
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json front = nlohmann::json::array();
  for (const BenchRow& r : report.rows) {
    const RenderSettings& s = r.config.settings;
    nlohmann::json passes = nlohmann::json::object();
    for (const PassMedian& p : r.passes) passes[p.pass] = num(p.ms);
    nlohmann::json ratios = nlohmann::json::array();
    for (double v : r.fetch_ratios) ratios.push_back(num(v));
    rows.push_back({
        {"config", r.config.label},
        {"axis", r.config.axis},
        {"settings",
         {{"technique", techniqueName(s.technique)},
          {"light_map_size", s.light_map_size},
          {"light_map_format", lightMapFormatPreferenceName(s.light_map_format)},
          {"blur_passes", s.blur_passes},
          {"poisson_taps", s.poisson_taps},
          {"shadow_map_size", s.shadow_map_size},
          {"dilation", s.dilation},
          {"hair_shadows", s.hair_shadows}}},
        {"error", r.error},
        {"light_map_size", r.light_map_size},
        {"light_map_format", r.light_map_format},
        {"blur_passes", r.blur_passes},
        {"taps_per_pass", r.taps_per_pass},
        {"median_frame_ms", num(r.frame_ms)},
        {"median_cpu_ms", num(r.cpu_ms)},
        {"time_ratio_vs_anchor", num(r.time_ratio)},
        {"median_pass_ms", passes},
        {"errors",
         {{"psnr_db", num(r.errors.psnr_db)},
          {"rmse", num(r.errors.rmse)},
          {"max_abs_error", num(r.errors.max_abs_error)},
          {"ssim", num(r.errors.ssim)},
          {"pixels", r.errors.pixels}}},
        {"copy_1tap_ms", num(r.copy_ms)},
        {"copy_1tap_cpu_finish_ms", num(r.copy_cpu_ms)},
        {"fetch_ratios", ratios},
        {"covered_fraction", num(r.covered_fraction)},
        {"render_target_bytes", r.render_target_bytes},
        {"on_pareto_front", r.on_front},
    });
    if (r.on_front) front.push_back(r.config.label);
  }
  const nlohmann::json j = {
      {"board", report.board},
      {"anchor", report.anchor},
      {"platform", report.platform},
      {"gl_renderer", report.gl_renderer},
      {"gl_version", report.gl_version},
      {"timing_method", report.timing_method},
      {"size", {report.width, report.height}},
      {"frames", report.frames},
      {"warmup", report.warmup},
      {"quick", report.quick},
      {"reference",
       {{"spacing_mm", report.reference_spacing_mm},
        {"compute_seconds", report.reference_compute_s},
        {"from_cache", report.reference_from_cache},
        {"head_pixels", report.head_pixels}}},
      {"anchor_remeasured_at_end_ms", num(report.anchor_end_ms)},
      {"notes", report.notes},
      {"pareto_front", front},
      {"seconds", report.seconds},
      {"rows", rows},
  };
  return j.dump(2) + "\n";
}

namespace {

int benchCommand(const BenchCommandOptions& options) {
  BoardConfig board = resolveBoardConfig(options.board);
  PlatformChoice platform = options.platform;
  if (platform == PlatformChoice::kAuto) {
    if (board.egl_platform == EglPlatformPreference::kEgl) platform = PlatformChoice::kEgl;
    if (board.egl_platform == EglPlatformPreference::kOsmesa) platform = PlatformChoice::kOsMesa;
  }
  Scene scene = loadSceneOrDefault(options.scene_path, options.sidecar);
  std::vector<std::string> attempts;
  std::unique_ptr<GlContext> context;
  try {
    context = createHeadlessContext(platform, &attempts);
  } catch (const PlatformError& e) {
    for (const auto& line : attempts) std::cerr << "skinrender: tried " << line << "\n";
    std::cerr << "skinrender: " << e.what() << "\n";
    return 1;
  }
  const GlCapabilities caps = detectCapabilities(*context);
  std::cerr << "skinrender: platform " << context->platformName() << " (" << context->detail()
            << "), GL_RENDERER " << caps.renderer << ", " << caps.version << "\n";
  for (const auto& w : fitBoardToLimits(&board, gpuLimitsOf(caps))) {
    std::cerr << "skinrender: warning: " << w << "\n";
  }
  // Fail on unwritable outputs now, not after the sweep.
  for (const auto& [option, path] : {std::pair<const char*, std::string>{"--csv", options.csv},
                                     {"--json", options.json},
                                     {"--plot", options.plot}}) {
    if (path.empty()) continue;
    const bool existed = std::filesystem::exists(path);
    const bool writable = static_cast<bool>(std::ofstream(path, std::ios::app));
    if (!existed) std::filesystem::remove(path);
    if (!writable) throw BadOption(std::string(option) + " " + path + ": cannot write");
  }

  ProgressBar progress;
  BenchCallbacks callbacks;
  callbacks.on_config = [&](int i, int n, const BenchConfig& c, const BenchRow* row) {
    progress.update(i, n, c, row);
  };
  callbacks.on_message = [&](const std::string& m) { progress.message(m); };
  BenchReport report = runBench(caps, scene, board, options.bench, callbacks);
  report.platform = context->platformName();

  std::cout << "skinrender bench: board " << report.board << ", " << report.width << "x"
            << report.height << ", " << report.frames << " frames after " << report.warmup
            << " warm-up, GL_RENDERER " << report.gl_renderer << " (" << report.gl_version
            << "), timing " << report.timing_method << "\n";
  std::cout << "reference: " << report.reference_spacing_mm << " mm spacing, " << report.head_pixels
            << " head pixels, " << (report.reference_from_cache ? "from the cache" : "computed")
            << " (" << fixed(report.reference_compute_s, 1) << " s to compute)\n";
  printBenchTable(std::cout, report);
  std::cout << "x_" << report.anchor << ": frame time / " << report.anchor
            << "'s, same run; fetch: median over blur passes of pass time / (taps x 1-tap "
               "copy time); *: on the Pareto front of (frame time, PSNR)\n";
  if (report.anchor_row >= 0) {
    const double first = report.rows[report.anchor_row].frame_ms;
    std::cout << report.anchor
              << " measured again after the sweep: " << fixed(report.anchor_end_ms, 2)
              << " ms (first " << fixed(first, 2) << " ms, drift "
              << fixed(100.0 * (report.anchor_end_ms / first - 1.0), 1) << "%)\n";
  }
  for (const auto& n : report.notes) std::cout << "note: " << n << "\n";
  std::cout << "sweep took " << fixed(report.seconds, 1) << " s\n";

  if (!options.csv.empty()) writeText("--csv", options.csv, benchCsv(report));
  if (!options.json.empty()) writeText("--json", options.json, benchJson(report));
  if (!options.plot.empty()) {
    try {
      writeBenchPlot(options.plot, report);
    } catch (const std::runtime_error& e) {
      throw BadOption(std::string("--plot: ") + e.what());
    }
  }
  return 0;
}

}  // namespace

int runBenchCommand(const BenchCommandOptions& options) {
  return reportFailures([&] { return benchCommand(options); });
}

}  // namespace skin
