#include "bench/bench_sweep.hpp"

#include "bench/bench_scatter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "gl/gl.hpp"
#include "gl/pass_timer.hpp"
#include "gl/texture.hpp"
#include "passes/copy_pass.hpp"
#include "reference/reference_renderer.hpp"
#include "render/renderer.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What `auto` resolves to on this context, as the renderer decides it.
LightMapFormatPreference resolvedFormat(LightMapFormatPreference preference,
                                        const GlCapabilities& caps) {
  if (preference == LightMapFormatPreference::kAuto) {
    return caps.half_float_render_targets ? LightMapFormatPreference::kRgba16f
                                          : LightMapFormatPreference::kRgba8;
  }
  return preference;
}

std::string anchorPresetName(const BoardConfig& board) {
  for (const QualityPreset& p : board.presets) {
    if (p.name == "high") return p.name;
  }
  if (board.presets.empty())
    throw std::invalid_argument("bench: board " + board.name + " has no presets");
  return board.presets.back().name;  // cheapest first by convention: the last is the richest
}

// The board and the preset as every command resolves them, at the bench's image size.
RenderSettings settingsForPreset(const BoardConfig& board, const QualityPreset& preset, int width,
                                 int height) {
  SettingsOverrides size;
  size.size = ImageSize{width, height};
  return resolveRenderSettings(board, preset.name, size);
}

struct Measured {
  std::vector<double> frame_ms;
  std::vector<double> cpu_ms;
  std::map<std::string, std::vector<double>> pass_ms;
  std::vector<std::string> pass_order;  // first frame's execution order
};

// Warm-up frames first (shader compilation, first use of every target), then the measured ones.
Measured measureFrames(Renderer& renderer, int warmup, int frames) {
  Measured m;
  for (int f = 0; f < warmup + frames; ++f) {
    const FrameStats stats = renderer.renderFrame();
    if (f < warmup) continue;
    m.frame_ms.push_back(stats.gpu_ms);
    m.cpu_ms.push_back(stats.cpu_ms);
    std::map<std::string, int> seen;
    for (const PassTiming& p : stats.passes) {
      const int k = seen[p.pass]++;
      const std::string key = p.pass == "blur" || k > 0 ? p.pass + "#" + std::to_string(k) : p.pass;
      if (f == warmup) m.pass_order.push_back(key);
      m.pass_ms[key].push_back(p.ms);
    }
  }
  return m;
}

// The yardstick: a 1-tap copy of the row's final light map, in its format and size, timed
// with the same timer as the passes.
double measureCopy(const GlCapabilities& caps, const Renderer& renderer, int warmup, int frames,
                   double* covered_fraction, double* cpu_ms) {
  const int size = renderer.plan().light_map_size;
  const TextureFormat& format = renderer.lightMapFormat();
  // Values as the renderer holds them do not change the cost of a copy; uploading the light
  // map keeps the data (and any compression a driver might apply) the blur's.
  const std::vector<float> light = renderer.lightMapLinear();
  std::size_t covered = 0;
  for (std::size_t i = 3; i < light.size(); i += 4) covered += light[i] > 0.5f;
  *covered_fraction = light.empty() ? kNaN : static_cast<double>(covered) / (light.size() / 4);
  const RenderTarget source(size, size, format, DepthAttachment::kNone, "bench copy source");
  const RenderTarget target(size, size, format, DepthAttachment::kNone, "bench copy target");
  source.uploadRgbaFloat(light);
  const CopyPass copy(format.internal_format == formats::kRgba16f.internal_format);
  PassTimer timer(caps);
  // Ping-pong copies timed pass by pass, as the renderer times its blur passes (a software
  // renderer rasterizes a target when the next one is bound, so a lone pass times differently
  // from one in a chain); the first of each chain is dropped like a frame's warm-up.
  std::vector<double> ms;
  const RenderTarget* chain[2] = {&source, &target};
  for (int f = 0; f < warmup + frames; ++f) {
    for (int k = 0; k < 4; ++k) {
      timer.begin("copy");
      copy.run(*chain[k % 2], *chain[1 - k % 2]);
      timer.end();
    }
    const std::vector<PassTiming> t = timer.collect();
    if (f < warmup) continue;
    for (std::size_t k = 1; k < t.size(); ++k) ms.push_back(t[k].ms);
  }
  // The same copy timed by the CPU around glFinish: a cross-check of the timer query, which
  // a software renderer may close before its rasterizer threads have finished.
  std::vector<double> cpu;
  for (int f = 0; f < frames; ++f) {
    glFinish();
    const double start = nowMs();
    copy.run(source, target);
    glFinish();
    cpu.push_back(nowMs() - start);
  }
  *cpu_ms = medianOf(cpu);
  return medianOf(ms);
}

void resolveOptions(const BoardConfig& board, BenchOptions* o) {
  if (o->frames == 0) o->frames = o->quick ? 3 : 10;
  if (o->warmup < 0) o->warmup = o->quick ? 1 : 2;
  if (o->width == 0 || o->height == 0) {
    o->width = o->quick ? 200 : board.output_width;
    o->height = o->quick ? 120 : board.output_height;
  }
  if (o->reference_spacing_mm <= 0.0) {
    o->reference_spacing_mm = o->quick ? 1.0 : ReferenceOptions{}.sample_spacing_mm;
  }
  if (o->frames < 1 || o->frames > 10000) {
    throw std::invalid_argument("--frames " + std::to_string(o->frames) + ": outside 1..10000");
  }
  if (o->warmup > 1000) {
    throw std::invalid_argument("--warmup " + std::to_string(o->warmup) + ": outside 0..1000");
  }
  if (o->width < 1 || o->height < 1 || o->width > 16384 || o->height > 16384) {
    throw std::invalid_argument("--size " + std::to_string(o->width) + "x" +
                                std::to_string(o->height) + ": each side must be in 1..16384");
  }
  // The section's reference renders 4x finer maps (medium: a 4096 light map): minutes on
  // llvmpipe, too long for a quick run unless asked for alone.
  if (o->quick && !o->temporal_only) o->temporal = false;
  if (o->temporal_frames == 0) o->temporal_frames = o->quick ? 4 : 10;
  if (o->temporal_width == 0 || o->temporal_height == 0) {
    o->temporal_width = o->quick ? 160 : 320;
    o->temporal_height = o->quick ? 120 : 240;
  }
  if (o->temporal_frames < 2 || o->temporal_frames > 1000) {
    throw std::invalid_argument("temporal frames " + std::to_string(o->temporal_frames) +
                                ": outside 2..1000");
  }
}

// The temporal-stability section: every preset and plain (the anchor's settings with Lambert),
// each through a slow orbit and a slow turn of the key light, against the same motion with 4x
// finer light and shadow maps.
void runTemporalSection(const GlCapabilities& caps, const Scene& scene, const BoardConfig& board,
                        const BenchOptions& options,
                        const std::function<void(const std::string&)>& message,
                        BenchReport* report) {
  report->temporal_options.frames = options.temporal_frames;
  report->temporal_width = options.temporal_width;
  report->temporal_height = options.temporal_height;
  std::vector<std::pair<std::string, RenderSettings>> configs;
  for (const QualityPreset& p : board.presets) {
    configs.emplace_back(
        p.name, settingsForPreset(board, p, options.temporal_width, options.temporal_height));
  }
  RenderSettings plain = settingsForPreset(board, board.preset(anchorPresetName(board)),
                                           options.temporal_width, options.temporal_height);
  plain.technique = Technique::kPlain;
  configs.emplace_back("plain", plain);
  for (const auto& [name, settings] : configs) {
    for (TemporalMotion motion : {TemporalMotion::kCameraOrbit, TemporalMotion::kLightRotation}) {
      TemporalRow row;
      row.config = name;
      row.motion = motion;
      row.light_map_size = settings.technique == Technique::kPlain ? 0 : settings.light_map_size;
      row.shadow_map_size = settings.shadow_map_size;
      message("temporal: " + name + ", " + temporalMotionName(motion) + " ...");
      try {
        const TemporalMeasure measure =
            measureTemporalStability(caps, scene, settings, motion, report->temporal_options);
        row.errors = measure.errors;
        row.reference_light_map_size =
            settings.technique == Technique::kPlain ? 0 : measure.reference.light_map_size;
        row.reference_shadow_map_size = measure.reference.shadow_map_size;
        row.seconds = measure.seconds;
      } catch (const std::runtime_error& e) {  // GlError (e.g. GL_OUT_OF_MEMORY) and the like
        row.error = e.what();
        message("temporal: " + name + ", " + temporalMotionName(motion) + ": " + row.error);
      }
      report->temporal.push_back(row);
    }
  }
}

// One configuration: its frames, the per-pass medians, the error against the reference and the
// fetch-rate yardstick. Throws what the GPU throws (GlError, e.g. GL_OUT_OF_MEMORY).
void measureRow(const GlCapabilities& caps, const Scene& scene, const ReferenceImage& reference,
                const BenchOptions& options, AccuracyProbe* probe, BenchRow* row,
                BenchReport* report) {
  Renderer renderer(caps, scene, row->config.settings);
  if (report->timing_method.empty()) report->timing_method = renderer.timingMethod();
  const Measured m = measureFrames(renderer, options.warmup, options.frames);
  row->frame_ms = medianOf(m.frame_ms);
  row->cpu_ms = medianOf(m.cpu_ms);
  for (const std::string& pass : m.pass_order) {
    row->passes.push_back({pass, medianOf(m.pass_ms.at(pass))});
  }
  const std::vector<std::uint8_t> image = renderer.finalImageRgba8();
  row->errors =
      compareImages(image, reference.srgb_rgba, options.width, options.height, 4, reference.mask);
  report->head_pixels = row->errors.pixels;
  row->render_target_bytes = renderer.renderTargetBytes();
  row->msaa_samples = renderer.msaaSamples();
  row->chart_fill = renderer.chartFill() ? *renderer.chartFill() : kNaN;
  const FramePlan& plan = renderer.plan();
  row->light_map_size = plan.light_map_size;
  row->blur_passes = plan.count(PassKind::kBlur);
  row->copy_ms = kNaN;
  row->copy_cpu_ms = kNaN;
  row->covered_fraction = kNaN;
  if (plan.light_map_size > 0) {
    row->light_map_format = renderer.lightMapFormat().name;
    row->copy_ms = measureCopy(caps, renderer, options.warmup, options.frames,
                               &row->covered_fraction, &row->copy_cpu_ms);
    // Blur pass j of the frame ran kernel blur_index of the plan's j-th blur pass.
    std::vector<int> blur_kernel;
    for (const PlannedPass& p : plan.passes) {
      if (p.kind == PassKind::kBlur) blur_kernel.push_back(p.blur_index);
    }
    const auto& kernels = renderer.blurKernels();
    for (std::size_t j = 0; j < blur_kernel.size(); ++j) {
      const std::string key = "blur#" + std::to_string(j);
      const auto it = std::find_if(row->passes.begin(), row->passes.end(),
                                   [&](const PassMedian& p) { return p.pass == key; });
      const int k = blur_kernel[j];
      if (it == row->passes.end() || k < 0 || static_cast<std::size_t>(k) >= kernels.size()) {
        continue;
      }
      const int taps = static_cast<int>(kernels[static_cast<std::size_t>(k)].taps.size());
      row->taps_per_pass = taps;
      row->fetch_ratios.push_back(it->ms / (taps * row->copy_ms));
    }
  }
  if (row->taps_per_pass == 0 && row->blur_passes > 0) {
    row->taps_per_pass = row->config.settings.poisson_taps + 1;
  }
  // After the timings: the measures below read back and redraw.
  if (probe) {
    try {
      probe->measureHead(renderer, row->config.settings, row);
      probe->measureSlab(row->config.settings, row);
    } catch (const std::runtime_error& e) {  // the timings stand; the measures say why not
      report->notes.push_back(row->config.label + ": accuracy measures failed: " + e.what());
    }
  }
}

}  // namespace

double medianOf(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::vector<BenchConfig> designSweep(const BoardConfig& board, const GlCapabilities& caps,
                                     const BenchOptions& given, std::vector<std::string>* notes) {
  BenchOptions options = given;
  resolveOptions(board, &options);
  auto note = [&](const std::string& text) {
    if (notes) notes->push_back(text);
  };
  const std::string anchor_name = anchorPresetName(board);
  const RenderSettings anchor =
      settingsForPreset(board, board.preset(anchor_name), options.width, options.height);

  std::vector<BenchConfig> configs;
  // The presets, as the board ships them.
  for (const QualityPreset& p : board.presets) {
    configs.push_back(
        {p.name, "preset", settingsForPreset(board, p, options.width, options.height)});
  }
  // Baselines a user would pick instead: the anchor's settings with another diffuse model.
  {
    BenchConfig plain{"plain", "technique", anchor};
    plain.settings.technique = Technique::kPlain;
    configs.push_back(plain);
    BenchConfig preintegrated{"preintegrated", "technique", anchor};
    preintegrated.settings.technique = Technique::kPreintegrated;
    configs.push_back(preintegrated);
    // The first LUT, the 2-D profile on the ring, beside the line-integrated one it was
    // replaced by: what the change bought.
    BenchConfig radial{"preintegrated radial", "technique", preintegrated.settings};
    radial.settings.preintegrated_profile = PreintegratedProfile::kRadial;
    configs.push_back(radial);
  }
  const int max_light_map =
      std::min(caps.max_texture_size > 0 ? caps.max_texture_size : 16384,
               board.max_light_map_size > 0 ? board.max_light_map_size : 16384);
  auto vary = [&](const std::string& axis, const std::string& label, auto change) {
    BenchConfig row{label, axis, anchor};
    change(&row.settings);
    configs.push_back(row);
  };
  const std::vector<int> light_maps =
      options.quick ? std::vector<int>{128} : std::vector<int>{128, 256, 512, 1024, 2048};
  for (int size : light_maps) {
    if (size == anchor.light_map_size) continue;
    if (size > max_light_map) {
      note("lightmap " + std::to_string(size) + ": skipped, above this context's and board's " +
           "limit " + std::to_string(max_light_map));
      continue;
    }
    vary("light_map_size", "lightmap " + std::to_string(size),
         [size](RenderSettings* s) { s->light_map_size = size; });
  }
  const std::vector<int> passes =
      options.quick ? std::vector<int>{0} : std::vector<int>{0, 1, 2, 3, 4, 6, 8};
  for (int k : passes) {
    if (k == anchor.blur_passes) continue;
    vary("blur_passes", "passes " + std::to_string(k),
         [k](RenderSettings* s) { s->blur_passes = k; });
  }
  if (!options.quick) {
    for (int t : {4, 8, 12, 16, 24, 32}) {
      if (t == anchor.poisson_taps) continue;
      vary("taps", "taps " + std::to_string(t), [t](RenderSettings* s) { s->poisson_taps = t; });
    }
  }
  if (!options.quick) {
    // The cheap corner, where presets for weak boards live: the one-axis sweeps above all
    // keep the anchor's light map, so they cannot show what a small map with few passes buys.
    for (int size : {256, 512, 1024}) {
      if (size > max_light_map) continue;
      for (int k : {1, 2, 3}) {
        vary("candidates", std::to_string(size) + ", " + std::to_string(k) + "x8",
             [size, k](RenderSettings* s) {
               s->light_map_size = size;
               s->blur_passes = k;
               s->poisson_taps = 8;
             });
      }
    }
  }
  const LightMapFormatPreference anchor_format = resolvedFormat(anchor.light_map_format, caps);
  for (LightMapFormatPreference f :
       {LightMapFormatPreference::kRgba8, LightMapFormatPreference::kRgba16f}) {
    if (f == anchor_format) continue;
    if (f == LightMapFormatPreference::kRgba16f && !caps.half_float_render_targets) {
      note("rgba16f: skipped, not colour-renderable on this context");
      continue;
    }
    vary("format", lightMapFormatPreferenceName(f),
         [f](RenderSettings* s) { s->light_map_format = f; });
  }
  const bool cull = anchor.cull;
  vary("culling", cull ? "no cull" : "cull", [cull](RenderSettings* s) { s->cull = !cull; });
  return configs;
}

std::vector<bool> paretoFront(const std::vector<TradePoint>& points) {
  auto usable = [](const TradePoint& p) {
    return std::isfinite(p.time_ms) && !std::isnan(p.accuracy);
  };
  std::vector<bool> front(points.size(), false);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!usable(points[i])) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j) {
      if (j == i || !usable(points[j])) continue;
      const TradePoint& a = points[j];
      const TradePoint& b = points[i];
      dominated = a.time_ms <= b.time_ms && a.accuracy >= b.accuracy &&
                  (a.time_ms < b.time_ms || a.accuracy > b.accuracy);
    }
    front[i] = !dominated;
  }
  return front;
}

BenchReport runBench(const GlCapabilities& caps, const Scene& scene, const BoardConfig& board,
                     const BenchOptions& given, const BenchCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  BenchOptions options = given;
  resolveOptions(board, &options);
  auto message = [&](const std::string& text) {
    if (callbacks.on_message) callbacks.on_message(text);
  };

  BenchReport report;
  report.board = board.name;
  report.anchor = anchorPresetName(board);
  report.gl_renderer = caps.renderer;
  report.gl_version = caps.version;
  report.width = options.width;
  report.height = options.height;
  report.frames = options.frames;
  report.warmup = options.warmup;
  report.quick = options.quick;
  report.reference_spacing_mm = options.reference_spacing_mm;
  if (options.temporal_only) {
    runTemporalSection(caps, scene, board, options, message, &report);
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }
  const std::vector<BenchConfig> configs = designSweep(board, caps, options, &report.notes);
  for (const auto& n : report.notes) message(n);

  // The truth, once per run, at the bench's size and the scene's camera (cached on disk).
  ReferenceOptions ref_options;
  ref_options.width = options.width;
  ref_options.height = options.height;
  ref_options.sample_spacing_mm = options.reference_spacing_mm;
  ref_options.cache_dir = options.cache_dir;
  ref_options.use_cache = options.use_cache;
  message("reference: " + std::to_string(options.width) + "x" + std::to_string(options.height) +
          " at " + std::to_string(options.reference_spacing_mm) + " mm spacing (" +
          (options.use_cache ? "cached by scene+camera hash" : "cache off") + ")");
  const ReferenceImage reference = renderReference(scene, ref_options);
  for (const auto& w : reference.warnings) message("reference: warning: " + w);
  report.reference_compute_s = reference.compute_seconds;
  report.reference_from_cache = reference.from_cache;
  message(std::string("reference: ") +
          (reference.from_cache
               ? "loaded from " + reference.cache_path
               : "computed in " + std::to_string(reference.compute_seconds) + " s"));

  // The scattering measures' own truths: per shadow configuration the reference on the GPU's
  // visibility with and without scattering (computed on first use), and builtin:slab's edge.
  AccuracyProbe probe(caps, scene, ref_options, message);
  probe.measureReferenceEdge(&report);

  for (std::size_t i = 0; i < configs.size(); ++i) {
    const BenchConfig& config = configs[i];
    const int total = static_cast<int>(configs.size());
    if (callbacks.on_config) callbacks.on_config(static_cast<int>(i), total, config, nullptr);
    BenchRow row;
    row.config = config;
    try {
      measureRow(caps, scene, reference, options, &probe, &row, &report);
    } catch (const std::runtime_error& e) {  // GlError (e.g. GL_OUT_OF_MEMORY) and the like
      row.error = e.what();
      message(config.label + ": " + row.error);
    }
    report.rows.push_back(row);
    if (callbacks.on_config) {
      callbacks.on_config(static_cast<int>(i), total, config, &report.rows.back());
    }
  }

  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    if (report.rows[i].config.axis == "preset" && report.rows[i].config.label == report.anchor &&
        report.rows[i].ok()) {
      report.anchor_row = static_cast<int>(i);
    }
  }
  // The anchor once more at the end: how far the machine drifted during the sweep (other
  // work on shared cores, thermal limits), so a reader knows how much a ratio can be trusted.
  if (report.anchor_row >= 0) {
    try {
      Renderer renderer(caps, scene, report.rows[report.anchor_row].config.settings);
      report.anchor_end_ms =
          medianOf(measureFrames(renderer, options.warmup, options.frames).frame_ms);
    } catch (const std::runtime_error& e) {
      message("anchor re-measure: " + std::string(e.what()));
    }
  }
  std::vector<TradePoint> points;
  for (const BenchRow& row : report.rows) {
    points.push_back(row.ok() ? TradePoint{row.frame_ms, -row.scatter_error[0]}
                              : TradePoint{kNaN, kNaN});
  }
  const std::vector<bool> front = paretoFront(points);
  const double anchor_ms = report.anchor_row >= 0 ? report.rows[report.anchor_row].frame_ms : kNaN;
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    report.rows[i].on_front = front[i];
    report.rows[i].time_ratio = report.rows[i].ok() ? report.rows[i].frame_ms / anchor_ms : kNaN;
  }
  if (options.temporal) runTemporalSection(caps, scene, board, options, message, &report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace skin
