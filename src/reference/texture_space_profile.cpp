#include "reference/texture_space_profile.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include "scene/skin_profile.hpp"

namespace skin {
namespace {

// A chart texel's light and a 1 for the weight, or all zeros off the charts: the gather then
// needs no branch per tap, and Σ f·g·P gives the weighted sum and its normaliser together. Four
// floats as one vector (GCC/Clang vector extension: SSE on x86, NEON on Arm), so a tap is one
// multiply-add of a vector.
typedef float Gathered __attribute__((vector_size(16)));

// Σ_{x0 ≤ x ≤ x1} f[|x − tx|] · row[x]. Four accumulators, so consecutive taps do not wait on
// each other's add (a single chain runs at one tap per add latency, ~4× slower).
Gathered rowSum(const float* f, const Gathered* row, int tx, int x0, int x1) {
  Gathered acc[4] = {};
  int x = x0;
  for (; x + 3 < tx; x += 4) {
    acc[0] += f[tx - x] * row[x];
    acc[1] += f[tx - x - 1] * row[x + 1];
    acc[2] += f[tx - x - 2] * row[x + 2];
    acc[3] += f[tx - x - 3] * row[x + 3];
  }
  for (; x < tx; ++x) acc[0] += f[tx - x] * row[x];
  for (; x + 3 <= x1; x += 4) {
    acc[0] += f[x - tx] * row[x];
    acc[1] += f[x - tx + 1] * row[x + 1];
    acc[2] += f[x - tx + 2] * row[x + 2];
    acc[3] += f[x - tx + 3] * row[x + 3];
  }
  for (; x <= x1; ++x) acc[0] += f[x - tx] * row[x];
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

void checkLength(const char* name, std::size_t have, std::size_t want) {
  if (have != want) {
    throw std::invalid_argument("applySkinProfileInTextureSpace: " + std::string(name) + " holds " +
                                std::to_string(have) + " floats, " + std::to_string(want) +
                                " expected");
  }
}

struct Job {
  int size;
  const std::vector<Gathered>* gathered;
  const std::vector<std::uint8_t>* chart;
  const std::vector<float>* mm_per_texel_uv;
  const std::vector<float>* kernel_multiplier;
  double window_sigmas;
  std::vector<float>* out;
};

// table[d] = exp(−a·d²) for d = 0 .. size − 1, by the recurrence exp(−a(d+1)²) = exp(−a·d²) ·
// exp(−a(2d+1)): two exps per table instead of one per entry (the exps were a third of the time).
void gaussianTable(double a, std::vector<float>* table) {
  const double step2 = std::exp(-2.0 * a);
  double value = 1.0, ratio = std::exp(-a);
  for (float& t : *table) {
    t = static_cast<float>(value);
    value *= ratio;
    ratio *= step2;
  }
}

// One chart texel: Σ_i w_i · (Σ_q G_i E(q) / Σ_q G_i), the tables f, g reused across rows.
void blurTexel(const Job& job, int tx, int ty, std::vector<float>* fx, std::vector<float>* gy) {
  const int size = job.size;
  const std::size_t t = static_cast<std::size_t>(ty) * size + tx;
  const double su = (*job.mm_per_texel_uv)[2 * t];
  const double sv = (*job.mm_per_texel_uv)[2 * t + 1];
  const double m = job.kernel_multiplier->empty() ? 1.0 : (*job.kernel_multiplier)[t];
  const Gathered* rows = job.gathered->data();
  double result[3] = {0.0, 0.0, 0.0};
  for (const SkinProfileGaussian& gaussian : skinProfileGaussians()) {
    const double variance = gaussian.variance_mm2 * m * m;
    const double reach_mm = job.window_sigmas * std::sqrt(variance);
    const int reach_x = static_cast<int>(std::floor(reach_mm / su));
    const int reach_y = static_cast<int>(std::floor(reach_mm / sv));
    fx->resize(static_cast<std::size_t>(reach_x) + 1);
    gy->resize(static_cast<std::size_t>(reach_y) + 1);
    gaussianTable(su * su / (2.0 * variance), fx);
    gaussianTable(sv * sv / (2.0 * variance), gy);
    double sum[4] = {0.0, 0.0, 0.0, 0.0};
    const int y0 = std::max(0, ty - reach_y), y1 = std::min(size - 1, ty + reach_y);
    for (int y = y0; y <= y1; ++y) {
      const int dy = std::abs(y - ty);
      // The disc |d| ≤ reach: this row's half-width in texels.
      const double left_mm2 = reach_mm * reach_mm - (dy * sv) * (dy * sv);
      if (left_mm2 < 0.0) continue;
      const int half = std::min(reach_x, static_cast<int>(std::floor(std::sqrt(left_mm2) / su)));
      const int x0 = std::max(0, tx - half), x1 = std::min(size - 1, tx + half);
      const Gathered* row = rows + static_cast<std::size_t>(y) * size;
      const Gathered row_sum = rowSum(fx->data(), row, tx, x0, x1);
      const double weight_y = (*gy)[dy];
      for (int k = 0; k < 4; ++k) sum[k] += weight_y * row_sum[k];
    }
    // sum[3] ≥ 1: t itself is a chart texel with f(0)·g(0) = 1.
    for (int c = 0; c < 3; ++c) result[c] += gaussian.weight[c] * (sum[c] / sum[3]);
  }
  for (int c = 0; c < 3; ++c) (*job.out)[3 * t + c] = static_cast<float>(result[c]);
}

void blurRows(const Job& job, std::atomic<int>* next_row) {
  std::vector<float> fx, gy;
  for (int y = next_row->fetch_add(1); y < job.size; y = next_row->fetch_add(1)) {
    for (int x = 0; x < job.size; ++x) {
      if ((*job.chart)[static_cast<std::size_t>(y) * job.size + x]) blurTexel(job, x, y, &fx, &gy);
    }
  }
}

}  // namespace

std::vector<std::uint8_t> chartTexels(const LightMapTexels& light,
                                      const std::vector<float>& stretch_coverage) {
  const std::size_t n = static_cast<std::size_t>(std::max(light.size, 0)) * light.size;
  checkLength("coverage", light.coverage.size(), n);
  checkLength("stretch_coverage", stretch_coverage.size(), n);
  std::vector<std::uint8_t> chart(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    chart[i] = light.coverage[i] >= 0.5f && stretch_coverage[i] >= 0.5f ? 1 : 0;
  }
  return chart;
}

std::vector<float> applySkinProfileInTextureSpace(const LightMapTexels& unblurred,
                                                  const std::vector<float>& mm_per_texel_uv,
                                                  const std::vector<float>& stretch_coverage,
                                                  const std::vector<float>& kernel_multiplier,
                                                  const TextureProfileOptions& options) {
  if (unblurred.size <= 0) {
    throw std::invalid_argument("applySkinProfileInTextureSpace: light map size " +
                                std::to_string(unblurred.size));
  }
  if (!(options.window_sigmas > 0.0)) {
    throw std::invalid_argument("applySkinProfileInTextureSpace: window_sigmas " +
                                std::to_string(options.window_sigmas) + " (must be positive)");
  }
  const std::size_t n = static_cast<std::size_t>(unblurred.size) * unblurred.size;
  checkLength("rgb", unblurred.rgb.size(), 3 * n);
  checkLength("mm_per_texel_uv", mm_per_texel_uv.size(), 2 * n);
  if (!kernel_multiplier.empty()) checkLength("kernel_multiplier", kernel_multiplier.size(), n);
  const std::vector<std::uint8_t> chart = chartTexels(unblurred, stretch_coverage);

  std::vector<Gathered> gathered(n, Gathered{0.f, 0.f, 0.f, 0.f});  // 16-byte aligned (C++17)
  for (std::size_t i = 0; i < n; ++i) {
    if (!chart[i]) continue;
    const double su = mm_per_texel_uv[2 * i], sv = mm_per_texel_uv[2 * i + 1];
    const double m = kernel_multiplier.empty() ? 1.0 : kernel_multiplier[i];
    if (!(su > 0.0) || !(sv > 0.0) || !std::isfinite(su) || !std::isfinite(sv) || !(m > 0.0) ||
        !std::isfinite(m)) {
      throw std::invalid_argument(
          "applySkinProfileInTextureSpace: chart texel " + std::to_string(i % unblurred.size) +
          "," + std::to_string(i / unblurred.size) + " has mm per texel " + std::to_string(su) +
          " x " + std::to_string(sv) + " and multiplier " + std::to_string(m) +
          " (must be finite and positive)");
    }
    gathered[i] =
        Gathered{unblurred.rgb[3 * i], unblurred.rgb[3 * i + 1], unblurred.rgb[3 * i + 2], 1.f};
  }

  std::vector<float> out = unblurred.rgb;
  const Job job{unblurred.size,        &gathered, &chart, &mm_per_texel_uv, &kernel_multiplier,
                options.window_sigmas, &out};
  std::atomic<int> next_row{0};
  const int threads = std::max(1, options.threads);
  std::vector<std::thread> workers;
  for (int i = 1; i < threads; ++i) workers.emplace_back(blurRows, std::cref(job), &next_row);
  blurRows(job, &next_row);
  for (std::thread& w : workers) w.join();
  return out;
}

BlurErrors blurError(const std::vector<float>& cpu_blurred, const std::vector<float>& gpu_combined,
                     const std::vector<std::uint8_t>& chart_mask) {
  const std::size_t n = chart_mask.size();
  if (cpu_blurred.size() != 3 * n || gpu_combined.size() != 3 * n) {
    throw std::invalid_argument("blurError: images hold " + std::to_string(cpu_blurred.size()) +
                                " and " + std::to_string(gpu_combined.size()) + " floats, " +
                                std::to_string(n) + " texels of RGB need " + std::to_string(3 * n));
  }
  BlurErrors e;
  double diff2[3] = {0.0, 0.0, 0.0}, cpu2[3] = {0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    if (!chart_mask[i]) continue;
    bool finite = true;
    for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) {
      finite = finite && std::isfinite(cpu_blurred[k]) && std::isfinite(gpu_combined[k]);
    }
    if (!finite) {
      ++e.non_finite_texels;
      continue;
    }
    ++e.texels;
    for (int c = 0; c < 3; ++c) {
      const double cpu = cpu_blurred[3 * i + c];
      const double d = static_cast<double>(gpu_combined[3 * i + c]) - cpu;
      diff2[c] += d * d;
      cpu2[c] += cpu * cpu;
    }
  }
  for (int c = 0; c < 3; ++c) {
    e.relative_l2[c] =
        cpu2[c] > 0.0 ? std::sqrt(diff2[c] / cpu2[c]) : std::numeric_limits<double>::quiet_NaN();
  }
  return e;
}

}  // namespace skin
