#include "bench/bench_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/image_io.hpp"

namespace skin {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{30, 30, 30};
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kSweep{70, 120, 200};
constexpr Rgb kPreset{230, 120, 20};
constexpr Rgb kBaseline{200, 30, 40};
constexpr Rgb kFront{20, 140, 60};

struct Box {
  int x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
};

// 1, 2, 5 × 10^k steps that give about `target` ticks over [lo, hi].
double niceStep(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string formatNumber(double v) {
  char buf[32];
  if (std::abs(v) >= 100 || v == std::floor(v)) {
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  } else if (std::abs(v) >= 10) {
    std::snprintf(buf, sizeof(buf), "%.1f", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%.2g", v);
  }
  return buf;
}

}  // namespace

PlotCanvas drawBenchPlot(const BenchReport& report, int width, int height) {
  PlotCanvas canvas(width, height, kWhite);
  const int left = 90, right = width - 30, top = 70, bottom = height - 70;

  std::vector<const BenchRow*> rows;
  for (const BenchRow& r : report.rows) {
    if (r.ok() && std::isfinite(r.frame_ms) && r.frame_ms > 0 && !std::isnan(r.errors.psnr_db)) {
      rows.push_back(&r);
    }
  }
  // Exact images (PSNR +Inf) sit on the top edge.
  double t_lo = 1e300, t_hi = 0, p_lo = 1e300, p_hi = -1e300;
  for (const BenchRow* r : rows) {
    t_lo = std::min(t_lo, r->frame_ms);
    t_hi = std::max(t_hi, r->frame_ms);
    if (std::isfinite(r->errors.psnr_db)) {
      p_lo = std::min(p_lo, r->errors.psnr_db);
      p_hi = std::max(p_hi, r->errors.psnr_db);
    }
  }
  if (rows.empty()) {
    t_lo = 1;
    t_hi = 10;
    p_lo = 20;
    p_hi = 40;
  }
  if (p_lo > p_hi) p_lo = p_hi = 40;
  const bool log_x = t_hi / t_lo > 10.0;
  double x_lo, x_hi;
  if (log_x) {
    x_lo = std::log10(t_lo) - 0.08;
    x_hi = std::log10(t_hi) + 0.08;
  } else {
    const double pad = std::max((t_hi - t_lo) * 0.08, t_hi * 0.05 + 1e-9);
    x_lo = std::max(t_lo - pad, 0.0);
    x_hi = t_hi + pad;
  }
  const double y_pad = std::max((p_hi - p_lo) * 0.1, 0.5);
  const double y_lo = p_lo - y_pad, y_hi = p_hi + y_pad;
  auto px = [&](double t) {
    const double v = log_x ? std::log10(t) : t;
    return left + static_cast<int>(std::lround((v - x_lo) / (x_hi - x_lo) * (right - left)));
  };
  auto py = [&](double psnr) {
    if (!std::isfinite(psnr)) return top;
    return bottom - static_cast<int>(std::lround((psnr - y_lo) / (y_hi - y_lo) * (bottom - top)));
  };

  // Grid and ticks.
  const double y_step = niceStep(y_lo, y_hi, 6);
  for (double v = std::ceil(y_lo / y_step) * y_step; v <= y_hi; v += y_step) {
    const int y = py(v);
    canvas.line(left, y, right, y, kGrid);
    const std::string s = formatNumber(v);
    canvas.text(left - 8 - PlotCanvas::textWidth(s), y - 3, s, kInk);
  }
  std::vector<double> x_ticks;
  if (log_x) {
    for (int e = static_cast<int>(std::floor(x_lo)); e <= static_cast<int>(std::ceil(x_hi)); ++e) {
      for (double m : {1.0, 2.0, 5.0}) {
        const double t = m * std::pow(10.0, e);
        if (std::log10(t) >= x_lo && std::log10(t) <= x_hi) x_ticks.push_back(t);
      }
    }
  } else {
    const double step = niceStep(x_lo, x_hi, 8);
    for (double v = std::ceil(x_lo / step) * step; v <= x_hi; v += step) x_ticks.push_back(v);
  }
  for (double t : x_ticks) {
    const int x = px(t);
    canvas.line(x, top, x, bottom, kGrid);
    const std::string s = formatNumber(t);
    canvas.text(x - PlotCanvas::textWidth(s) / 2, bottom + 8, s, kInk);
  }
  canvas.line(left, bottom, right, bottom, kInk);
  canvas.line(left, top, left, bottom, kInk);
  const std::string x_title = std::string("MEDIAN FRAME TIME, MS (") +
                              (log_x ? "LOG SCALE, " : "") + report.timing_method +
                              ")  - FASTER IS LEFT";
  canvas.text((left + right - PlotCanvas::textWidth(x_title, 2)) / 2, bottom + 28, x_title, kInk,
              2);
  canvas.textVertical(18, (top + bottom + PlotCanvas::textWidth("PSNR VS REFERENCE, DB", 2)) / 2,
                      "PSNR VS REFERENCE, DB", kInk, 2);
  const std::string title = "SKINRENDER BENCH: " + report.board + " (" +
                            std::to_string(report.width) + "X" + std::to_string(report.height) +
                            ", HEAD PIXELS, " + std::to_string(report.frames) + " FRAMES)";
  canvas.text(left, 14, title, kInk, 2);
  canvas.text(left, 40, "GL_RENDERER: " + report.gl_renderer, kInk);

  // The front: its points in time order, joined.
  std::vector<const BenchRow*> front;
  for (const BenchRow* r : rows) {
    if (r->on_front) front.push_back(r);
  }
  std::sort(front.begin(), front.end(),
            [](const BenchRow* a, const BenchRow* b) { return a->frame_ms < b->frame_ms; });
  for (std::size_t i = 1; i < front.size(); ++i) {
    canvas.line(px(front[i - 1]->frame_ms), py(front[i - 1]->errors.psnr_db),
                px(front[i]->frame_ms), py(front[i]->errors.psnr_db), kFront, 2);
  }

  // Dots: the sweep under the presets and baselines.
  std::vector<Box> taken;
  auto kind = [](const BenchRow* r) {
    return r->config.axis == "preset" ? 2 : r->config.axis == "technique" ? 1 : 0;
  };
  std::vector<const BenchRow*> order = rows;
  std::stable_sort(order.begin(), order.end(),
                   [&](const BenchRow* a, const BenchRow* b) { return kind(a) < kind(b); });
  for (const BenchRow* r : order) {
    const int x = px(r->frame_ms), y = py(r->errors.psnr_db);
    const int k = kind(r);
    if (r->on_front) canvas.ring(x, y, k ? 10 : 8, kFront, 2);
    if (k == 2) {
      canvas.disc(x, y, 6, kPreset);
    } else if (k == 1) {
      canvas.fillRect(x - 5, y - 5, x + 5, y + 5, kBaseline);
    } else {
      canvas.disc(x, y, 4, kSweep);
    }
    taken.push_back({x - 10, y - 10, x + 10, y + 10});
  }
  // Labels, most important first, each at the first free spot around its dot.
  std::vector<const BenchRow*> labelled = order;
  std::reverse(labelled.begin(), labelled.end());
  for (const BenchRow* r : labelled) {
    const int k = kind(r);
    const int scale = k ? 2 : 1;
    const Rgb color = k == 2 ? kPreset : k == 1 ? kBaseline : kSweep;
    const std::string s = r->config.label;
    const int w = PlotCanvas::textWidth(s, scale), h = PlotCanvas::textHeight(scale);
    const int x = px(r->frame_ms), y = py(r->errors.psnr_db);
    const int candidates[][2] = {{x + 12, y - h / 2},     {x - 12 - w, y - h / 2},
                                 {x - w / 2, y - 14 - h}, {x - w / 2, y + 14},
                                 {x + 12, y - 14 - h},    {x - 12 - w, y + 14},
                                 {x + 12, y + 14},        {x - 12 - w, y - 14 - h}};
    for (const auto& c : candidates) {
      const Box box{c[0] - 1, c[1] - 1, c[0] + w, c[1] + h};
      if (box.x0 < 0 || box.x1 >= width || box.y0 < top - 20 || box.y1 >= bottom) continue;
      if (std::any_of(taken.begin(), taken.end(), [&](const Box& t) { return t.overlaps(box); })) {
        continue;
      }
      canvas.fillRect(box.x0, box.y0, box.x1, box.y1, kWhite);
      canvas.text(c[0], c[1], s, color, scale);
      taken.push_back(box);
      break;
    }
  }
  // The dots again on top of any label box that clipped them.
  for (const BenchRow* r : order) {
    const int x = px(r->frame_ms), y = py(r->errors.psnr_db);
    const int k = kind(r);
    if (k == 2) canvas.disc(x, y, 6, kPreset);
    if (k == 1) canvas.fillRect(x - 5, y - 5, x + 5, y + 5, kBaseline);
    if (k == 0) canvas.disc(x, y, 4, kSweep);
  }

  // Legend, bottom right inside the axes.
  const int lx = right - 250, ly = bottom - 78;
  canvas.fillRect(lx - 8, ly - 8, right - 6, bottom - 6, kWhite);
  canvas.disc(lx + 6, ly + 4, 6, kPreset);
  canvas.text(lx + 20, ly + 1, "BOARD PRESET", kInk);
  canvas.fillRect(lx + 1, ly + 14, lx + 11, ly + 24, kBaseline);
  canvas.text(lx + 20, ly + 16, "OTHER TECHNIQUE", kInk);
  canvas.disc(lx + 6, ly + 34, 4, kSweep);
  canvas.text(lx + 20, ly + 31, "ONE SETTING CHANGED FROM " + report.anchor, kInk);
  canvas.ring(lx + 6, ly + 50, 8, kFront, 2);
  canvas.line(lx + 20, ly + 50, lx + 40, ly + 50, kFront, 2);
  canvas.text(lx + 46, ly + 47, "PARETO FRONT", kInk);
  return canvas;
}

void writeBenchPlot(const std::string& path, const BenchReport& report) {
  const PlotCanvas canvas = drawBenchPlot(report);
  writePng(path, canvas.width(), canvas.height(), 4, canvas.rgba());
}

}  // namespace skin
