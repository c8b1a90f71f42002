#include "passes/blur_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>

namespace skin {

std::vector<glm::vec2> poissonDiscTaps(int count, std::uint32_t seed) {
  std::vector<glm::vec2> taps{{0.0f, 0.0f}};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (int k = 0; k < count; ++k) {
    // Best candidate: of many random points, keep the one farthest from those already kept.
    glm::vec2 best{0.0f};
    float best_distance = -1.0f;
    for (int c = 0; c < 64; ++c) {
      glm::vec2 p;
      do {
        p = {unit(rng), unit(rng)};
      } while (glm::dot(p, p) > 1.0f);
      float nearest = 1e9f;
      for (const auto& q : taps) nearest = std::min(nearest, glm::distance(p, q));
      if (nearest > best_distance) {
        best_distance = nearest;
        best = p;
      }
    }
    taps.push_back(best);
  }
  float farthest = 0.0f;
  for (const auto& t : taps) farthest = std::max(farthest, glm::length(t));
  if (farthest > 0.0f) {
    for (auto& t : taps) t /= farthest;
  }
  return taps;
}

std::vector<glm::vec2> sunflowerDiscTaps(int count) {
  std::vector<glm::vec2> taps{{0.0f, 0.0f}};
  for (int k = 0; k < count; ++k) {
    const float r = std::sqrt((static_cast<float>(k) + 0.5f) / static_cast<float>(count));
    const float angle = 2.39996323f * static_cast<float>(k);
    taps.push_back({r * std::cos(angle), r * std::sin(angle)});
  }
  const float farthest = count > 0 ? glm::length(taps.back()) : 0.0f;
  if (farthest > 0.0f) {
    for (auto& t : taps) t /= farthest;
  }
  return taps;
}

glm::dvec3 discreteVariance(const std::vector<glm::vec2>& taps,
                            const std::vector<glm::vec3>& weights, float radius_mm) {
  glm::dvec3 sum_w(0.0);
  glm::dvec3 sum_wr2(0.0);
  for (std::size_t i = 0; i < taps.size(); ++i) {
    const double r2 = static_cast<double>(glm::dot(taps[i], taps[i])) * radius_mm * radius_mm;
    sum_w += glm::dvec3(weights[i]);
    sum_wr2 += glm::dvec3(weights[i]) * r2;
  }
  // Per-axis variance of an isotropic 2-D filter is half its mean squared radius.
  return 0.5 * sum_wr2 / glm::max(sum_w, glm::dvec3(1e-30));
}

namespace {

// Per-axis variance of the taps weighted by exp(-r^2 / 2 sigma^2).
double weightedVariance(const std::vector<glm::vec2>& taps, double radius_mm, double sigma_mm) {
  double sum_w = 0.0, sum_wr2 = 0.0;
  for (const auto& t : taps) {
    const double r2 = static_cast<double>(glm::dot(t, t)) * radius_mm * radius_mm;
    const double w = std::exp(-r2 / (2.0 * sigma_mm * sigma_mm));
    sum_w += w;
    sum_wr2 += w * r2;
  }
  return 0.5 * sum_wr2 / sum_w;
}

// The Gaussian tap-weight sigma that gives the taps exactly `target` per-axis variance;
// weightedVariance grows monotonically with sigma, so bisect (in log space).
double solveSigma(const std::vector<glm::vec2>& taps, double radius_mm, double target) {
  double lo = 1e-4 * radius_mm, hi = 1e4 * radius_mm;
  if (target >= weightedVariance(taps, radius_mm, hi)) return hi;
  for (int i = 0; i < 100; ++i) {
    const double mid = std::sqrt(lo * hi);
    if (weightedVariance(taps, radius_mm, mid) < target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return std::sqrt(lo * hi);
}

}  // namespace

// --- The stage fit --------------------------------------------------------------------------

namespace {

// Share of a normalised 2-D Gaussian's energy within radius r (per-axis variance v); a delta
// (v = 0) holds all of it from r = 0 on.
double encircledEnergy(double variance_mm2, double r_mm) {
  if (variance_mm2 <= 0.0) return 1.0;
  return 1.0 - std::exp(-r_mm * r_mm / (2.0 * variance_mm2));
}

// The profile's Gaussians this narrow (sigma 0.1 mm) are a delta: far below a light-map texel
// of any head the renderer draws, so no pass should be spent on them. The CPU reference makes
// the same call (ReferenceOptions::delta_variance_mm2), so fit and truth agree on what is sharp.
constexpr double kDeltaVarianceMm2 = 0.01;

double profileEncircledEnergy(int channel, double r_mm) {
  double e = 0.0;
  for (const auto& g : skinProfileGaussians()) {
    const double v = g.variance_mm2 <= kDeltaVarianceMm2 ? 0.0 : g.variance_mm2;
    e += g.weight[channel] * (r_mm == 0.0 && v > 0.0 ? 0.0 : encircledEnergy(v, r_mm));
  }
  return e;
}

// Radii the fit samples E(r) at: log-spaced, so every scale of the profile (sigma 0.08 mm to
// 2.7 mm) counts alike.
const std::vector<double>& fitRadii() {
  static const std::vector<double> radii = [] {
    const int n = 240;
    std::vector<double> r;
    r.reserve(n);
    for (int i = 0; i < n; ++i) r.push_back(0.01 * std::pow(4000.0, i / (n - 1.0)));
    return r;
  }();
  return radii;
}

constexpr double kConstraintWeight = 30.0;

// Non-negative least squares (Lawson & Hanson) on the normal equations: min |Ax - b|, x >= 0,
// with AtA (n x n, row-major) and Atb given. n is at most a few dozen.
std::vector<double> solveNnls(const std::vector<double>& ata, const std::vector<double>& atb,
                              int n) {
  std::vector<double> x(n, 0.0);
  std::vector<bool> passive(n, false);
  // Solves the unconstrained problem on the passive set (Gauss with partial pivoting; a tiny
  // ridge keeps equal stages from making it singular).
  auto solvePassive = [&](std::vector<double>& z) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i)
      if (passive[i]) idx.push_back(i);
    const int m = static_cast<int>(idx.size());
    std::vector<double> a(static_cast<std::size_t>(m) * (m + 1));
    double trace = 0.0;
    for (int i = 0; i < m; ++i) trace += ata[idx[i] * n + idx[i]];
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) a[i * (m + 1) + j] = ata[idx[i] * n + idx[j]];
      a[i * (m + 1) + i] += 1e-13 * trace;
      a[i * (m + 1) + m] = atb[idx[i]];
    }
    for (int c = 0; c < m; ++c) {
      int pivot = c;
      for (int r = c + 1; r < m; ++r)
        if (std::abs(a[r * (m + 1) + c]) > std::abs(a[pivot * (m + 1) + c])) pivot = r;
      for (int k = 0; k <= m; ++k) std::swap(a[c * (m + 1) + k], a[pivot * (m + 1) + k]);
      const double d = a[c * (m + 1) + c];
      if (d == 0.0) continue;
      for (int r = 0; r < m; ++r) {
        if (r == c) continue;
        const double f = a[r * (m + 1) + c] / d;
        for (int k = c; k <= m; ++k) a[r * (m + 1) + k] -= f * a[c * (m + 1) + k];
      }
    }
    z.assign(n, 0.0);
    for (int i = 0; i < m; ++i) {
      const double d = a[i * (m + 1) + i];
      z[idx[i]] = d != 0.0 ? a[i * (m + 1) + m] / d : 0.0;
    }
  };
  for (int outer = 0; outer < 3 * n + 10; ++outer) {
    // Gradient of -|Ax - b|^2 / 2: Atb - AtA x.
    int best = -1;
    double best_gradient = 1e-12;
    for (int i = 0; i < n; ++i) {
      if (passive[i]) continue;
      double g = atb[i];
      for (int j = 0; j < n; ++j) g -= ata[i * n + j] * x[j];
      if (g > best_gradient) {
        best_gradient = g;
        best = i;
      }
    }
    if (best < 0) break;
    passive[best] = true;
    for (int inner = 0; inner < 3 * n + 10; ++inner) {
      std::vector<double> z;
      solvePassive(z);
      bool feasible = true;
      for (int i = 0; i < n; ++i) feasible &= !passive[i] || z[i] > 0.0;
      if (feasible) {
        x = z;
        break;
      }
      // Step from x towards z until the first passive variable reaches zero; drop it.
      double alpha = 1.0;
      for (int i = 0; i < n; ++i) {
        if (passive[i] && z[i] <= 0.0) alpha = std::min(alpha, x[i] / (x[i] - z[i]));
      }
      for (int i = 0; i < n; ++i) {
        x[i] += alpha * (z[i] - x[i]);
        if (passive[i] && x[i] <= 1e-15) {
          passive[i] = false;
          x[i] = 0.0;
        }
      }
    }
  }
  return x;
}

struct StageFit {
  std::vector<double> variances;    // cumulative, per stage; stage 0 = 0 (the delta)
  std::vector<glm::dvec3> weights;  // per stage, per channel
  double cost = 0.0;                // summed squared residual of all channels
};

// The stage weights for fixed cumulative variances, per channel.
StageFit fitWeights(const std::vector<double>& variances) {
  StageFit fit;
  fit.variances = variances;
  const int n = static_cast<int>(variances.size());
  fit.weights.assign(n, glm::dvec3(0.0));
  const glm::dvec3 profile_variance = skinProfileVariance();
  for (int c = 0; c < 3; ++c) {
    std::vector<double> ata(static_cast<std::size_t>(n) * n, 0.0), atb(n, 0.0);
    double btb = 0.0;
    auto addRow = [&](const std::vector<double>& row, double b) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) ata[i * n + j] += row[i] * row[j];
        atb[i] += row[i] * b;
      }
      btb += b * b;
    };
    std::vector<double> row(n);
    for (double r : fitRadii()) {
      for (int k = 0; k < n; ++k) row[k] = encircledEnergy(variances[k], r);
      addRow(row, profileEncircledEnergy(c, r));
    }
    for (int k = 0; k < n; ++k) row[k] = kConstraintWeight;
    addRow(row, kConstraintWeight);
    for (int k = 0; k < n; ++k) row[k] = kConstraintWeight * variances[k] / profile_variance[c];
    addRow(row, kConstraintWeight);
    std::vector<double> w = solveNnls(ata, atb, n);
    // The energy row holds the sum near 1; make it exact, so no pass count brightens or dims.
    double total = 0.0;
    for (double x : w) total += x;
    if (total > 0.0) {
      for (double& x : w) x /= total;
    } else {
      w.assign(n, 0.0);
      w[0] = 1.0;
    }
    // |Aw - b|^2 = w'AtAw - 2 w'Atb + b'b.
    double cost = btb;
    for (int i = 0; i < n; ++i) {
      cost -= 2.0 * w[i] * atb[i];
      for (int j = 0; j < n; ++j) cost += w[i] * ata[i * n + j] * w[j];
    }
    fit.cost += std::max(cost, 0.0);
    for (int k = 0; k < n; ++k) fit.weights[k][c] = w[k];
  }
  return fit;
}

// Cumulative variances from log increments (increments keep the stages ordered).
std::vector<double> fromIncrements(const std::vector<double>& log_increments) {
  std::vector<double> v{0.0};
  for (double u : log_increments) v.push_back(v.back() + std::exp(u));
  return v;
}

StageFit fitStages(int passes) {
  // Start: a geometric ladder over the profile's own range of variances.
  std::vector<double> ladder;
  ladder.reserve(static_cast<std::size_t>(passes));
  const double lo = 0.0484, hi = 7.41;
  for (int k = 0; k < passes; ++k) {
    ladder.push_back(passes == 1 ? std::sqrt(lo * hi) : lo * std::pow(hi / lo, k / (passes - 1.0)));
  }
  std::vector<double> u;
  double previous = 0.0;
  for (double v : ladder) {
    u.push_back(std::log(v - previous));
    previous = v;
  }
  StageFit best = fitWeights(fromIncrements(u));
  if (passes > 5) return best;
  for (double step : {1.0, 0.5, 0.25, 0.12, 0.06, 0.03, 0.015}) {
    for (int sweep = 0; sweep < 12; ++sweep) {
      bool improved = false;
      for (int k = 0; k < passes; ++k) {
        for (double sign : {-1.0, 1.0}) {
          std::vector<double> trial = u;
          trial[k] += sign * step;
          const StageFit fit = fitWeights(fromIncrements(trial));
          if (fit.cost < best.cost * (1.0 - 1e-9)) {
            best = fit;
            u = trial;
            improved = true;
          }
        }
      }
      if (!improved) break;
    }
  }
  return best;
}

// The fit depends only on the pass count; renderers, LOD levels and tests ask for the same
// counts over and over.
StageFit cachedStageFit(int passes) {
  static std::mutex mutex;
  static std::map<int, StageFit> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(passes);
  if (it == cache.end()) it = cache.emplace(passes, fitStages(passes)).first;
  return it->second;
}

// The pattern every pass rotates. A sunflower rather than the best-candidate Poisson disc: what
// a viewer sees at a shadow edge is the stages' edge response, the taps' offsets projected on
// the edge's normal, and with a dozen taps the best-candidate pattern's projection changes with
// the edge's angle. Simulated over edge angles 0-180 degrees (blurLightMapRow, 0.117 mm texels),
// red's 10-90% width against the profile's: 3 x 12 passes -11% to +20% with the best-candidate
// pattern, -7% to +6% with the sunflower; 4 x 12 -11% to +12% and -3% to +6%.
std::vector<glm::vec2> blurPassTaps(int disc_taps) {
  return sunflowerDiscTaps(std::max(disc_taps, 1));
}

// One pass over a row of samples: out[i] = sum_t w_t in(i + offset_t), the offsets in samples,
// `in` read with linear interpolation and clamped at the ends (the poisson_blur.frag lookup on
// a light map that is constant across the row).
void blurRowOnce(const std::vector<double>& in, const std::vector<double>& offsets,
                 const std::vector<double>& weights, std::vector<double>* out) {
  const int n = static_cast<int>(in.size());
  out->assign(in.size(), 0.0);
  for (std::size_t t = 0; t < offsets.size(); ++t) {
    const double whole = std::floor(offsets[t]);
    const double frac = offsets[t] - whole;
    const int shift = static_cast<int>(whole);
    const double w0 = weights[t] * (1.0 - frac), w1 = weights[t] * frac;
    for (int i = 0; i < n; ++i) {
      const int a = std::clamp(i + shift, 0, n - 1), b = std::clamp(i + shift + 1, 0, n - 1);
      (*out)[i] += w0 * in[a] + w1 * in[b];
    }
  }
}

}  // namespace

double bilinearReconstructionVariance(double spacing_mm) {
  return spacing_mm * spacing_mm / 6.0;
}

double downsampleVariance(double from_mm, double to_mm) {
  return to_mm > from_mm ? (to_mm * to_mm - from_mm * from_mm) / 12.0 : 0.0;
}

namespace {

// What the levels add to stage `stage` (>= 1) on top of its passes' own variances, split in
// what its texels hold (`in_texels`: the downsampling into its pass and the pass's taps) and
// what the final pass's read-back adds (`read_back`). Zero without spacings.
struct LevelVariance {
  double in_texels = 0.0;
  double read_back = 0.0;
};
LevelVariance levelVariance(const std::vector<double>& stage_spacing_mm, int stage) {
  LevelVariance v;
  const auto at = [&](int s) {
    return static_cast<std::size_t>(s) < stage_spacing_mm.size()
               ? stage_spacing_mm[static_cast<std::size_t>(s)]
               : 0.0;
  };
  if (stage <= 0) return v;
  v.in_texels =
      downsampleVariance(at(stage - 1), at(stage)) + bilinearReconstructionVariance(at(stage));
  v.read_back = bilinearReconstructionVariance(at(stage));
  return v;
}

}  // namespace

glm::dvec3 profileFitResidual(const std::vector<BlurPassKernel>& kernels) {
  return profileFitResidual(kernels, {});
}

glm::dvec3 profileFitResidual(const std::vector<BlurPassKernel>& kernels,
                              const std::vector<double>& stage_spacing_mm) {
  // Stage 0 (the input, a delta) and the cumulative variance of each stage, per channel: the
  // passes' own, plus the reconstruction of the stage's level when it is read back.
  std::vector<glm::dvec3> variances{glm::dvec3(0.0)};
  std::vector<glm::dvec3> weights{
      glm::dvec3(kernels.empty() ? glm::vec3(1.0f) : kernels.front().source_weight)};
  glm::dvec3 in_texels(0.0);  // the stage's texels: passes, downsampling and taps so far
  for (std::size_t k = 0; k < kernels.size(); ++k) {
    const LevelVariance level = levelVariance(stage_spacing_mm, static_cast<int>(k) + 1);
    in_texels += kernels[k].variance_mm2 + glm::dvec3(level.in_texels);
    variances.push_back(in_texels + glm::dvec3(level.read_back));
    weights.push_back(glm::dvec3(kernels[k].stage_weight));
  }
  glm::dvec3 worst(0.0);
  const int steps = 4000;
  for (int i = 0; i <= steps; ++i) {
    // r = 0 first (a delta holds its light there, the profile none), then log-spaced to 50 mm.
    const double r = i == 0 ? 0.0 : 1e-3 * std::pow(5e4, (i - 1.0) / (steps - 1.0));
    for (int c = 0; c < 3; ++c) {
      double fit = 0.0;
      for (std::size_t s = 0; s < variances.size(); ++s) {
        const double e = variances[s][c] <= 0.0 ? 1.0
                         : r == 0.0             ? 0.0
                                                : encircledEnergy(variances[s][c], r);
        fit += weights[s][c] * e;
      }
      const double profile = profileEncircledEnergy(c, r);
      worst[c] = std::max(worst[c], std::abs(fit - profile));
    }
  }
  return worst;
}

std::vector<BlurPassKernel> fitBlurKernels(int passes, int disc_taps, float radius_scale) {
  return fitBlurKernels(passes, disc_taps, radius_scale, {});
}

std::vector<BlurPassKernel> fitBlurKernels(int passes, int disc_taps, float radius_scale,
                                           const std::vector<double>& stage_spacing_mm) {
  std::vector<BlurPassKernel> kernels;
  if (passes <= 0) return kernels;
  const std::vector<glm::vec2> base = blurPassTaps(disc_taps);
  const StageFit fit = cachedStageFit(passes);
  const double scale2 = static_cast<double>(radius_scale) * radius_scale;
  for (int p = 0; p < passes; ++p) {
    BlurPassKernel kernel;
    const double fitted = (fit.variances[p + 1] - fit.variances[p]) * scale2;
    // Stage p + 1 as read back = stage p as read back - its read-back + what this pass's
    // level adds + the pass: the pass adds the fitted increment less the levels' share.
    const LevelVariance before = levelVariance(stage_spacing_mm, p);
    const LevelVariance after = levelVariance(stage_spacing_mm, p + 1);
    const double levels = after.in_texels + after.read_back - before.read_back;
    const double target = std::max(fitted - levels, 0.05 * fitted);
    const double radius_mm = 2.5 * std::sqrt(target);
    kernel.radius_mm = static_cast<float>(radius_mm);
    // Rotate each pass's pattern by the golden angle so repeated passes do not reinforce the
    // same tap directions (the sum of passes approaches an isotropic Gaussian).
    const float angle = 2.39996323f * static_cast<float>(p);
    const float c = std::cos(angle), s = std::sin(angle);
    for (const auto& t : base) kernel.taps.push_back({c * t.x - s * t.y, s * t.x + c * t.y});
    const double sigma = solveSigma(kernel.taps, radius_mm, target);
    for (const auto& t : kernel.taps) {
      const double r2 = static_cast<double>(glm::dot(t, t)) * radius_mm * radius_mm;
      kernel.weights.push_back(
          glm::vec3(static_cast<float>(std::exp(-r2 / (2.0 * sigma * sigma)))));
    }
    // Normalised per channel: the shader divides by the weight it finds anyway, but weights
    // that sum to 1 keep its accumulator within fp16 range on mediump-only GPUs.
    glm::vec3 sum(0.0f);
    for (const auto& w : kernel.weights) sum += w;
    for (auto& w : kernel.weights) w /= sum;
    kernel.variance_mm2 = discreteVariance(kernel.taps, kernel.weights, kernel.radius_mm);
    kernel.stage_weight = glm::vec3(fit.weights[p + 1]);
    if (p == 0) kernel.source_weight = glm::vec3(fit.weights[0]);
    kernels.push_back(std::move(kernel));
  }
  return kernels;
}

std::vector<glm::dvec3> blurLightMapRow(const std::vector<BlurPassKernel>& kernels,
                                        const std::vector<double>& stage0, double mm_per_texel) {
  std::vector<glm::dvec3> sum(stage0.size(), glm::dvec3(1.0));
  if (kernels.empty()) {
    for (std::size_t i = 0; i < stage0.size(); ++i) sum[i] = glm::dvec3(stage0[i]);
    return sum;
  }
  for (std::size_t i = 0; i < stage0.size(); ++i)
    sum[i] = glm::dvec3(kernels.front().source_weight) * stage0[i];
  std::vector<double> offsets, weights, next;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> row = stage0;
    for (const BlurPassKernel& k : kernels) {
      offsets.clear();
      weights.clear();
      double total = 0.0;
      for (const auto& w : k.weights) total += w[c];
      for (std::size_t t = 0; t < k.taps.size(); ++t) {
        offsets.push_back(static_cast<double>(k.taps[t].x) * k.radius_mm / mm_per_texel);
        weights.push_back(k.weights[t][c] / total);
      }
      blurRowOnce(row, offsets, weights, &next);
      row.swap(next);
      for (std::size_t i = 0; i < row.size(); ++i) sum[i][c] += k.stage_weight[c] * row[i];
    }
  }
  return sum;
}

namespace {

// One 2x level down, full coverage: the DownsamplePass's 2x2 mean on a row constant along v.
std::vector<double> downsampleRow(const std::vector<double>& row) {
  std::vector<double> half(row.size() / 2);
  for (std::size_t i = 0; i < half.size(); ++i) half[i] = 0.5 * (row[2 * i] + row[2 * i + 1]);
  return half;
}

// Linear interpolation of `level` (texel centres at (j + 1/2) / n) at the centres of a row
// `scale` times finer, clamped to the level's outermost centres: the final pass's bilinear
// lookup of a stage's level.
std::vector<double> readBackRow(const std::vector<double>& level, int scale) {
  const int n = static_cast<int>(level.size());
  std::vector<double> row(level.size() * static_cast<std::size_t>(scale));
  for (std::size_t i = 0; i < row.size(); ++i) {
    const double x = std::clamp((static_cast<double>(i) + 0.5) / scale - 0.5, 0.0, n - 1.0);
    const int j = std::min(static_cast<int>(std::floor(x)), n - 1);
    const int k = std::min(j + 1, n - 1);
    const double f = x - j;
    row[i] =
        (1.0 - f) * level[static_cast<std::size_t>(j)] + f * level[static_cast<std::size_t>(k)];
  }
  return row;
}

}  // namespace

std::vector<std::vector<glm::dvec3>> blurLightMapRowStages(
    const std::vector<BlurPassKernel>& kernels, const std::vector<double>& stage0,
    double mm_per_texel, const std::vector<int>& pass_levels) {
  std::vector<std::vector<glm::dvec3>> stages(kernels.size() + 1,
                                              std::vector<glm::dvec3>(stage0.size()));
  for (std::size_t i = 0; i < stage0.size(); ++i) stages[0][i] = glm::dvec3(stage0[i]);
  std::vector<double> offsets, weights, next;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> row = stage0;  // the previous stage at its own level
    int row_level = 0;
    for (std::size_t p = 0; p < kernels.size(); ++p) {
      const BlurPassKernel& k = kernels[p];
      const int level = p < pass_levels.size() ? std::max(pass_levels[p], 0) : 0;
      if (level < row_level) {
        throw std::invalid_argument("blurLightMapRowStages: pass " + std::to_string(p) +
                                    " runs finer than the stage it reads");
      }
      const int scale = 1 << level;
      if (stage0.size() % static_cast<std::size_t>(scale) != 0) {
        throw std::invalid_argument("blurLightMapRowStages: a row of " +
                                    std::to_string(stage0.size()) + " texels has no level " +
                                    std::to_string(level));
      }
      for (; row_level < level; ++row_level) row = downsampleRow(row);
      const double level_mm_per_texel = mm_per_texel * scale;
      offsets.clear();
      weights.clear();
      double total = 0.0;
      for (const auto& w : k.weights) total += w[c];
      for (std::size_t t = 0; t < k.taps.size(); ++t) {
        offsets.push_back(static_cast<double>(k.taps[t].x) * k.radius_mm / level_mm_per_texel);
        weights.push_back(k.weights[t][c] / total);
      }
      blurRowOnce(row, offsets, weights, &next);
      row.swap(next);
      const std::vector<double> read_back = level == 0 ? row : readBackRow(row, scale);
      for (std::size_t i = 0; i < read_back.size(); ++i) stages[p + 1][i][c] = read_back[i];
    }
  }
  return stages;
}

std::vector<glm::dvec3> sumStages(const std::vector<BlurPassKernel>& kernels,
                                  const std::vector<std::vector<glm::dvec3>>& stages) {
  std::vector<glm::dvec3> sum(stages.empty() ? 0 : stages.front().size(), glm::dvec3(0.0));
  const glm::dvec3 source_weight =
      kernels.empty() ? glm::dvec3(1.0) : glm::dvec3(kernels.front().source_weight);
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] = source_weight * stages[0][i];
  for (std::size_t k = 0; k < kernels.size() && k + 1 < stages.size(); ++k) {
    for (std::size_t i = 0; i < sum.size(); ++i) {
      sum[i] += glm::dvec3(kernels[k].stage_weight) * stages[k + 1][i];
    }
  }
  return sum;
}

}  // namespace skin
