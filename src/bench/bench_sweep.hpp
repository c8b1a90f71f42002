// `skinrender bench`, the measuring part: which configurations to run, running them against the
// CPU reference, the fetch-rate yardstick and the Pareto front of frame time against error.
// No printing and no files here (bench_report.hpp formats a run, the command writes it), so tests
// call it directly.
//
// The sweep is one factor at a time around the board's `high` preset (its most expensive one,
// when it has no `high`), plus every preset and the baselines: a full cross product of technique
// × light-map size × passes × taps × format is thousands of configurations, hours on llvmpipe,
// and one-factor rows already show what each setting costs and buys.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "bench/bench_temporal.hpp"
#include "config/board_config.hpp"
#include "config/render_settings.hpp"
#include "gl/capabilities.hpp"
#include "reference/image_metrics.hpp"
#include "scene/scene.hpp"

namespace skin {

struct BenchConfig {
  std::string label;  // "high", "plain", "lightmap 512", "passes 0", "taps 8", "rgba8", "no cull"
  // "preset", "technique", "light_map_size", "blur_passes", "taps", "format" or "culling": the
  // one factor this row changes from the anchor (presets change several).
  std::string axis;
  RenderSettings settings;
};

struct BenchOptions {
  bool quick = false;  // CI size: a few configurations at a small image size
  int frames = 0;      // measured frames per configuration; 0: 10 (quick: 3)
  int warmup = -1;     // frames rendered and dropped first; -1: 2 (quick: 1)
  int width = 0;       // 0: the board's output size (quick: 200x120)
  int height = 0;
  double reference_spacing_mm = 0.0;  // 0: the reference's default (quick: 1 mm)
  std::string cache_dir;              // reference cache; empty: the default folder
  bool use_cache = true;
  // The temporal-stability section (bench_temporal.hpp): every preset and plain, a slow orbit
  // and a slow key-light turn, at its own small size (the reference renders 4x finer maps).
  bool temporal = true;
  bool temporal_only = false;  // the section alone, no sweep
  int temporal_frames = 0;     // 0: 10 (quick: 4)
  int temporal_width = 0;      // 0: 320x240 (quick: 160x120)
  int temporal_height = 0;
};

// One value per colour channel, r, g, b; NaN where a row has no such measure.
using ChannelValues = std::array<double, 3>;
inline ChannelValues noChannelValues() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan, nan};
}

struct PassMedian {
  std::string pass;  // "shadow", "irradiance", "blur#0", "blur#1", ..., "final"
  double ms = 0.0;
};

struct BenchRow {
  BenchConfig config;
  std::string error;  // non-empty: the configuration could not run (the message says why)
  std::string light_map_format = "none";  // as the renderer chose it
  int light_map_size = 0;                 // from the frame plan; 0 without a light map
  int blur_passes = 0;                    // blur passes the plan runs
  int taps_per_pass = 0;                  // filtered taps per blur pass, the centre included
  double frame_ms = 0.0;                  // median over the measured frames of the passes' sum
  double cpu_ms = 0.0;                    // median wall time of renderFrame
  std::vector<PassMedian> passes;         // in execution order
  ImageErrors errors;                     // final image against the reference, head pixels
  // Scattering measures, per channel (see bench_scatter.hpp for how each is computed):
  // scatter_error: ‖(gpu − gpu_plain) − (ref_v − ref_v,noscatter)‖₂ / ‖ref_v − ref_v,noscatter‖₂
  //   over the head's skin pixels of diffuse-only linear images, ref_v on the GPU's visibility;
  // scatter_denominator: RMS over those pixels of ref_v − ref_v,noscatter (linear radiance);
  // blur_error: relative L2 over chart texels of the GPU's combined light map against the
  //   profile applied on the CPU to the GPU's own unblurred light map;
  // edge_*: on builtin:slab, the largest deviation from the closed-form edge response (in % of
  //   the step, outside ±0.25 mm of the fitted edge) and the 10–90% widths, at screen and at
  //   light-map resolution.
  ChannelValues scatter_error = noChannelValues();
  ChannelValues scatter_denominator = noChannelValues();
  double scatter_error_mean = std::numeric_limits<double>::quiet_NaN();  // √Σnum² / √Σden²
  // The same over the skin that is not thin (the reference's kMaskSkin pixels): the ears are
  // left out, where the reference's profile reaches through the flap from its other side and
  // a blur over one surface cannot follow.
  ChannelValues scatter_error_sheet = noChannelValues();
  ChannelValues blur_error = noChannelValues();
  ChannelValues edge_error = noChannelValues();
  ChannelValues edge_error_texture = noChannelValues();
  ChannelValues edge_width_mm = noChannelValues();
  ChannelValues edge_width_texture_mm = noChannelValues();
  // The fetch-rate yardstick, over a copy of this row's light map in its format: the median of
  // a 1-tap pass, and each blur pass's time / (taps_per_pass × copy_ms). NaN without a light map.
  double copy_ms = 0.0;
  double copy_cpu_ms = 0.0;          // the same copy, CPU time around glFinish (cross-check)
  std::vector<double> fetch_ratios;  // one per blur pass
  double covered_fraction = 0.0;     // light-map texels on a chart (the blur skips the rest)
  double chart_fill = 0.0;  // charts + dilation ring, from the stretch map; NaN without a blur
  int msaa_samples = 1;     // samples per pixel of the final pass, as allocated
  std::size_t render_target_bytes = 0;
  double time_ratio = 0.0;  // frame_ms / the anchor's frame_ms, same run
  bool on_front = false;    // on the Pareto front of (frame_ms, red scatter_error)
  bool ok() const { return error.empty(); }
};

struct BenchReport {
  std::string board;
  std::string anchor;  // the preset the sweep varies around
  std::string gl_renderer;
  std::string gl_version;
  std::string timing_method;  // "gpu-timer-query" or "cpu-finish"
  std::string platform;       // filled by the caller that made the context
  int width = 0;
  int height = 0;
  int frames = 0;
  int warmup = 0;
  bool quick = false;
  double reference_spacing_mm = 0.0;
  double reference_compute_s = 0.0;
  bool reference_from_cache = false;
  std::size_t head_pixels = 0;
  // builtin:slab's closed form E(x) = Σ w_i Φ((x − x₀)/σ_i): its 10–90% width per channel, and
  // the CPU reference's own largest deviation from it outside ±0.25 mm (% of the step).
  ChannelValues edge_width_model_mm = noChannelValues();
  ChannelValues reference_edge_error = noChannelValues();
  double anchor_end_ms = 0.0;      // the anchor measured again after the sweep (drift check)
  std::vector<std::string> notes;  // what was skipped and why
  std::vector<BenchRow> rows;
  int anchor_row = -1;
  // The temporal-stability section: per configuration, the orbit and the light turn.
  TemporalOptions temporal_options;
  int temporal_width = 0;
  int temporal_height = 0;
  std::vector<TemporalRow> temporal;
  double seconds = 0.0;
};

// Called before each configuration runs (row == nullptr) and after (row set); `message` lines
// (the reference being computed, skipped rows) go through on_message.
struct BenchCallbacks {
  std::function<void(int index, int total, const BenchConfig& config, const BenchRow* row)>
      on_config;
  std::function<void(const std::string& message)> on_message;
};

// The configurations of a run, in order: presets, baselines, then one factor at a time around
// the anchor. Values equal to the anchor's are left out (the anchor row stands for them);
// values this context cannot run are left out with a note.
std::vector<BenchConfig> designSweep(const BoardConfig& board, const GlCapabilities& caps,
                                     const BenchOptions& options,
                                     std::vector<std::string>* notes = nullptr);

// Runs the sweep on the current context. `board` should already be fitted to the context's
// limits (fitBoardToLimits). Throws std::invalid_argument for bad options and whatever the
// reference throws; a configuration that fails on the GPU becomes a row with `error` set.
BenchReport runBench(const GlCapabilities& caps, const Scene& scene, const BoardConfig& board,
                     const BenchOptions& options, const BenchCallbacks& callbacks = {});

// A point of the trade: lower time and higher accuracy are better (the bench's front uses the
// negated red scattering error).
struct TradePoint {
  double time_ms;
  double accuracy;
};
// on_front[i]: no other point is at least as fast and at least as accurate and strictly better
// in one of the two. Points with a non-finite time or a NaN accuracy are never on the front
// and dominate nothing; +Inf accuracy (an exact answer) is the best.
std::vector<bool> paretoFront(const std::vector<TradePoint>& points);

double medianOf(std::vector<double> values);

}  // namespace skin
