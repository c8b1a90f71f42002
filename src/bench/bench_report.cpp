#include "bench/bench_report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace skin {
namespace {

std::string joinRatios(const std::vector<double>& values, const char* separator) {
  std::string s;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) s += separator;
    s += formatNumber(values[i], 2);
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

// The per-channel measures, one CSV column per channel (NAME_r, NAME_g, NAME_b) and one [r, g, b]
// array in JSON, in this order. SSIM and PSNR per channel come from ImageErrors.
constexpr const char* kChannelColumns[] = {"psnr_db",
                                           "ssim",
                                           "scatter_error",
                                           "scatter_denominator",
                                           "scatter_error_sheet",
                                           "blur_error",
                                           "edge_error",
                                           "edge_error_texture",
                                           "edge_width_mm",
                                           "edge_width_texture_mm"};

std::string channelHeader(const std::string& name) {
  // psnr_db → psnr_r_db: the unit stays last.
  const std::size_t unit = name.rfind("_db") == name.size() - 3 ? name.size() - 3 : name.size();
  std::string header;
  for (const char* channel : {"_r", "_g", "_b"}) {
    if (!header.empty()) header += ',';
    header += name.substr(0, unit) + channel + name.substr(unit);
  }
  return header;
}

std::array<const ChannelValues*, 10> channelValuesOf(const BenchRow& r) {
  return {
      &r.errors.psnr_channel_db, &r.errors.ssim_channel,  &r.scatter_error, &r.scatter_denominator,
      &r.scatter_error_sheet,    &r.blur_error,           &r.edge_error,    &r.edge_error_texture,
      &r.edge_width_mm,          &r.edge_width_texture_mm};
}

}  // namespace

std::string formatNumber(double v, int digits) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

void printBenchTable(std::ostream& out, const BenchReport& report) {
  // The scattering columns are red's: red scatters widest, so it is where the techniques
  // differ (green's and blue's are in the CSV and JSON). RMSE, max error, SSIM and the copy
  // time are there too; the table keeps what a trade decision reads.
  // Labels and axes as wide as the longest ("preintegrated radial"), at least 14.
  int label_width = 14, axis_width = 14;
  for (const BenchRow& r : report.rows) {
    label_width = std::max(label_width, static_cast<int>(r.config.label.size()));
    axis_width = std::max(axis_width, static_cast<int>(r.config.axis.size()));
  }
  char line[640];
  const std::string ratio = "x_" + report.anchor;
  std::snprintf(line, sizeof(line),
                "%-*s %-*s %5s %-7s %2s %4s %4s %9s %7s %7s %7s %7s %8s %7s %7s %6s %s\n",
                label_width, "config", axis_width, "axis", "lmap", "format", "K", "taps", "msaa",
                "frame_ms", ratio.substr(0, 7).c_str(), "PSNR_dB", "scat_r", "sheet_r", "scat_den",
                "blur%_r", "edge%_r", "fetch", "front");
  out << line;
  for (const BenchRow& r : report.rows) {
    if (!r.ok()) {
      std::snprintf(line, sizeof(line), "%-*s %-*s failed: %s\n", label_width,
                    r.config.label.c_str(), axis_width, r.config.axis.c_str(), r.error.c_str());
      out << line;
      continue;
    }
    std::snprintf(
        line, sizeof(line),
        "%-*s %-*s %5d %-7s %2d %4d %4d %9s %7s %7s %7s %7s %8s %7s %7s %6s %s\n", label_width,
        r.config.label.c_str(), axis_width, r.config.axis.c_str(), r.light_map_size,
        r.light_map_format.c_str(), r.blur_passes, r.taps_per_pass, r.msaa_samples,
        formatNumber(r.frame_ms, 2).c_str(), formatNumber(r.time_ratio, 3).c_str(),
        formatNumber(r.errors.psnr_db, 2).c_str(), formatNumber(r.scatter_error[0], 3).c_str(),
        formatNumber(r.scatter_error_sheet[0], 3).c_str(),
        formatNumber(r.scatter_denominator[0], 5).c_str(),
        formatNumber(100.0 * r.blur_error[0], 2).c_str(), formatNumber(r.edge_error[0], 2).c_str(),
        formatNumber(medianOf(r.fetch_ratios), 2).c_str(), r.on_front ? "*" : "");
    out << line;
  }
}

void printTemporalTable(std::ostream& out, const BenchReport& report) {
  const TemporalOptions& t = report.temporal_options;
  out << "temporal stability: " << formatNumber(t.step_deg, 2) << " deg a frame, " << t.frames
      << " frames, " << report.temporal_width << "x" << report.temporal_height
      << ", against the same motion with " << t.reference_scale
      << "x finer light and shadow maps, unculled; skin pixels, linear radiance\n";
  char line[512];
  std::snprintf(line, sizeof(line), "%-14s %-6s %5s %6s %6s %6s %7s %7s %7s %7s %7s %7s %8s %7s\n",
                "config", "motion", "lmap", "shadow", "r_lmap", "r_shad", "rms%_r", "rms%_g",
                "rms%_b", "p99%_r", "p99%_g", "p99%_b", "motion%r", "s");
  out << line;
  for (const TemporalRow& r : report.temporal) {
    if (!r.ok()) {
      std::snprintf(line, sizeof(line), "%-14s %-6s failed: %s\n", r.config.c_str(),
                    temporalMotionName(r.motion), r.error.c_str());
      out << line;
      continue;
    }
    const TemporalErrors& e = r.errors;
    std::snprintf(line, sizeof(line),
                  "%-14s %-6s %5d %6d %6d %6d %7s %7s %7s %7s %7s %7s %8s %7s\n", r.config.c_str(),
                  temporalMotionName(r.motion), r.light_map_size, r.shadow_map_size,
                  r.reference_light_map_size, r.reference_shadow_map_size,
                  formatNumber(100.0 * e.rms_relative[0], 3).c_str(),
                  formatNumber(100.0 * e.rms_relative[1], 3).c_str(),
                  formatNumber(100.0 * e.rms_relative[2], 3).c_str(),
                  formatNumber(100.0 * e.p99_relative[0], 3).c_str(),
                  formatNumber(100.0 * e.p99_relative[1], 3).c_str(),
                  formatNumber(100.0 * e.p99_relative[2], 3).c_str(),
                  formatNumber(100.0 * e.motion_rms_relative[0], 2).c_str(),
                  formatNumber(r.seconds, 1).c_str());
    out << line;
  }
  out << "rms%: RMS over skin pixels and frame pairs of (change - the reference's change), % of "
         "the mean skin radiance; p99%: its 99th percentile; motion%r: the reference's own red "
         "change, the scale\n";
}

std::string benchCsv(const BenchReport& report) {
  std::ostringstream out;
  out << "config,axis,technique,light_map_size,light_map_format,blur_passes,taps_per_pass,"
         "frame_ms,cpu_ms,time_ratio_vs_"
      << report.anchor
      << ",psnr_db,rmse,max_abs_error,ssim,head_pixels,shadow_ms,irradiance_ms,blur_ms,"
         "final_ms,copy_ms,copy_cpu_finish_ms,covered_fraction,fetch_ratios,render_target_bytes,on_"
         "front,error,msaa_samples,chart_fill";
  for (const char* name : kChannelColumns) out << ',' << channelHeader(name);
  out << ",scatter_error_mean\n";
  for (const BenchRow& r : report.rows) {
    std::string error = r.error;
    for (char& c : error) {
      if (c == '"') c = '\'';
    }
    out << '"' << r.config.label << "\"," << r.config.axis << ','
        << techniqueName(r.config.settings.technique) << ',' << r.light_map_size << ','
        << r.light_map_format << ',' << r.blur_passes << ',' << r.taps_per_pass << ','
        << formatNumber(r.frame_ms, 4) << ',' << formatNumber(r.cpu_ms, 4) << ','
        << formatNumber(r.time_ratio, 4) << ',' << formatNumber(r.errors.psnr_db, 4) << ','
        << formatNumber(r.errors.rmse, 4) << ',' << formatNumber(r.errors.max_abs_error, 0) << ','
        << formatNumber(r.errors.ssim, 5) << ',' << r.errors.pixels << ','
        << formatNumber(passMs(r, "shadow"), 4) << ',' << formatNumber(passMs(r, "irradiance"), 4)
        << ',' << formatNumber(blurTotalMs(r), 4) << ',' << formatNumber(passMs(r, "final"), 4)
        << ',' << formatNumber(r.copy_ms, 4) << ',' << formatNumber(r.copy_cpu_ms, 4) << ','
        << formatNumber(r.covered_fraction, 4) << ",\"" << joinRatios(r.fetch_ratios, ";") << "\","
        << r.render_target_bytes << ',' << (r.on_front ? 1 : 0) << ",\"" << error << "\","
        << r.msaa_samples << ',' << formatNumber(r.chart_fill, 4);
    for (const ChannelValues* values : channelValuesOf(r)) {
      for (double v : *values) out << ',' << formatNumber(v, 6);
    }
    out << ',' << formatNumber(r.scatter_error_mean, 6) << "\n";
  }
  return out.str();
}

std::string benchJson(const BenchReport& report) {
  auto num = [](double v) -> nlohmann::json {
    if (std::isnan(v)) return nullptr;
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return v;
  };
  auto rgb = [&](const ChannelValues& values) {
    return nlohmann::json::array({num(values[0]), num(values[1]), num(values[2])});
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
          {"hair_shadows", s.hair_shadows},
          {"msaa_samples", s.msaa_samples}}},
        {"error", r.error},
        {"light_map_size", r.light_map_size},
        {"light_map_format", r.light_map_format},
        {"blur_passes", r.blur_passes},
        {"taps_per_pass", r.taps_per_pass},
        {"median_frame_ms", num(r.frame_ms)},
        {"median_cpu_ms", num(r.cpu_ms)},
        {"time_ratio_vs_anchor", num(r.time_ratio)},
        {"median_pass_ms", passes},
        // Against the ray-cast reference over the head's pixels, 8-bit sRGB: the whole picture.
        {"psnr_db", num(r.errors.psnr_db)},
        {"psnr_channel_db", rgb(r.errors.psnr_channel_db)},
        {"ssim", rgb(r.errors.ssim_channel)},
        {"ssim_mean", num(r.errors.ssim)},
        {"rmse", num(r.errors.rmse)},
        {"max_abs_error", num(r.errors.max_abs_error)},
        {"pixels", r.errors.pixels},
        // Scattering alone, per channel (bench_sweep.hpp says how each is measured).
        {"scatter_error", rgb(r.scatter_error)},
        {"scatter_denominator", rgb(r.scatter_denominator)},
        {"scatter_error_sheet", rgb(r.scatter_error_sheet)},
        {"scatter_error_mean", num(r.scatter_error_mean)},
        {"blur_error", rgb(r.blur_error)},
        {"edge_error", rgb(r.edge_error)},
        {"edge_error_texture", rgb(r.edge_error_texture)},
        {"edge_width_mm", rgb(r.edge_width_mm)},
        {"edge_width_texture_mm", rgb(r.edge_width_texture_mm)},
        {"copy_1tap_ms", num(r.copy_ms)},
        {"copy_1tap_cpu_finish_ms", num(r.copy_cpu_ms)},
        {"fetch_ratios", ratios},
        {"covered_fraction", num(r.covered_fraction)},
        {"chart_fill", num(r.chart_fill)},
        {"msaa_samples", r.msaa_samples},
        {"render_target_bytes", r.render_target_bytes},
        {"on_pareto_front", r.on_front},
    });
    if (r.on_front) front.push_back(r.config.label);
  }
  nlohmann::json temporal_rows = nlohmann::json::array();
  for (const TemporalRow& r : report.temporal) {
    const TemporalErrors& e = r.errors;
    temporal_rows.push_back({
        {"config", r.config},
        {"motion", temporalMotionName(r.motion)},
        {"error", r.error},
        {"light_map_size", r.light_map_size},
        {"shadow_map_size", r.shadow_map_size},
        {"reference_light_map_size", r.reference_light_map_size},
        {"reference_shadow_map_size", r.reference_shadow_map_size},
        {"rms_relative", rgb(e.rms_relative)},
        {"p99_relative", rgb(e.p99_relative)},
        {"motion_rms_relative", rgb(e.motion_rms_relative)},
        {"flicker_rms_relative", rgb(e.flicker_rms_relative)},
        {"test_flicker_rms_relative", rgb(e.test_flicker_rms_relative)},
        {"reference_flicker_rms_relative", rgb(e.reference_flicker_rms_relative)},
        {"mean_radiance", rgb(e.mean_radiance)},
        {"samples", e.samples},
        {"pairs", e.pairs},
        {"seconds", num(r.seconds)},
    });
  }
  const nlohmann::json temporal = {
      {"step_deg", report.temporal_options.step_deg},
      {"frames", report.temporal_options.frames},
      {"reference_scale", report.temporal_options.reference_scale},
      {"size", {report.temporal_width, report.temporal_height}},
      {"rows", temporal_rows},
  };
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
      {"edge_width_model_mm", rgb(report.edge_width_model_mm)},
      {"reference_edge_error", rgb(report.reference_edge_error)},
      {"anchor_remeasured_at_end_ms", num(report.anchor_end_ms)},
      {"notes", report.notes},
      {"pareto_front", front},
      {"seconds", report.seconds},
      {"rows", rows},
      {"temporal", temporal},
  };
  return j.dump(2) + "\n";
}

void printBenchSummary(std::ostream& out, const BenchReport& report) {
  if (report.rows.empty() && !report.temporal.empty()) {  // --temporal-only
    out << "skinrender bench: board " << report.board << ", GL_RENDERER " << report.gl_renderer
        << " (" << report.gl_version << ")\n";
    printTemporalTable(out, report);
    out << "took " << formatNumber(report.seconds, 1) << " s\n";
    return;
  }
  out << "skinrender bench: board " << report.board << ", " << report.width << "x" << report.height
      << ", " << report.frames << " frames after " << report.warmup << " warm-up, GL_RENDERER "
      << report.gl_renderer << " (" << report.gl_version << "), timing " << report.timing_method
      << "\n";
  out << "reference: " << report.reference_spacing_mm << " mm spacing, " << report.head_pixels
      << " head pixels, " << (report.reference_from_cache ? "from the cache" : "computed") << " ("
      << formatNumber(report.reference_compute_s, 1) << " s to compute)\n";
  printBenchTable(out, report);
  out << "x_" << report.anchor << ": frame time / " << report.anchor
      << "'s, same run; scat_r: red scattering error (0 exact, 1 no better than none) and "
         "sheet_r the same without the thin skin (ears), scat_den its denominator (RMS linear "
         "radiance); blur%_r: red texture-space blur error; "
         "edge%_r: red edge error on builtin:slab, % of the step; fetch: median over blur "
         "passes of pass time / (taps x 1-tap copy time); *: on the Pareto front of (frame "
         "time, red scattering error); -: not measured\n";
  const ChannelValues& model = report.edge_width_model_mm;
  if (!std::isnan(model[0])) {
    out << "edge response E(x): 10-90% width r/g/b " << formatNumber(model[0], 3) << "/"
        << formatNumber(model[1], 3) << "/" << formatNumber(model[2], 3)
        << " mm; the CPU reference deviates from it by "
        << formatNumber(report.reference_edge_error[0], 2) << "/"
        << formatNumber(report.reference_edge_error[1], 2) << "/"
        << formatNumber(report.reference_edge_error[2], 2) << "% of the step\n";
  }
  if (report.anchor_row >= 0) {
    const double first = report.rows[report.anchor_row].frame_ms;
    out << report.anchor
        << " measured again after the sweep: " << formatNumber(report.anchor_end_ms, 2)
        << " ms (first " << formatNumber(first, 2) << " ms, drift "
        << formatNumber(100.0 * (report.anchor_end_ms / first - 1.0), 1) << "%)\n";
  }
  for (const auto& n : report.notes) out << "note: " << n << "\n";
  if (!report.temporal.empty()) printTemporalTable(out, report);
  out << "sweep took " << formatNumber(report.seconds, 1) << " s\n";
}

}  // namespace skin
