#include "reference/edge_response.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "scene/skin_profile.hpp"

namespace skin {
namespace {

constexpr double kInvSqrt2 = 0.70710678118654752440;
constexpr double kInvSqrt2Pi = 0.39894228040143267794;

double standardNormalCdf(double z) {
  return 0.5 * std::erfc(-z * kInvSqrt2);
}
double standardNormalPdf(double z) {
  return kInvSqrt2Pi * std::exp(-0.5 * z * z);
}
// Ψ(z) = ∫_{-∞}^{z} Φ(t) dt = z Φ(z) + φ(z).
double integratedNormalCdf(double z) {
  return z * standardNormalCdf(z) + standardNormalPdf(z);
}

// Φ(x / σ) convolved with a centred box of width b (b > 0).
double boxedNormalCdf(double x, double sigma, double b) {
  return sigma / b *
         (integratedNormalCdf((x + 0.5 * b) / sigma) - integratedNormalCdf((x - 0.5 * b) / sigma));
}

// Below this the box is a delta: the closed form would cancel to noise.
constexpr double kMinBoxWidthMm = 1e-9;

// Normalised data and model at one trial edge position.
struct LevelFit {
  glm::dvec3 dark{0.0};
  glm::dvec3 step{0.0};
  double cost = std::numeric_limits<double>::infinity();
};

class EdgeObjective {
 public:
  EdgeObjective(const std::vector<double>& x, const std::vector<glm::dvec3>& v,
                const EdgeFilter& filter)
      : x_(x), v_(v), filter_(filter) {
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const glm::dvec3& value : v) {
      lo = glm::min(lo, value);
      hi = glm::max(hi, value);
    }
    // A fixed scale per channel, so the cost does not reward a trial x₀ for inflating the step.
    for (int c = 0; c < 3; ++c) {
      const double range = hi[c] - lo[c];
      inv_scale2_[c] = range > 0.0 ? 1.0 / (range * range) : 0.0;
    }
    model_.resize(x.size());
  }

  LevelFit fit(double edge_mm) {
    for (std::size_t k = 0; k < x_.size(); ++k) model_[k] = edgeResponse(x_[k] - edge_mm, filter_);
    LevelFit result;
    result.cost = 0.0;
    const double n = static_cast<double>(x_.size());
    for (int c = 0; c < 3; ++c) {
      double sm = 0.0, sv = 0.0;
      for (std::size_t k = 0; k < x_.size(); ++k) {
        sm += model_[k][c];
        sv += v_[k][c];
      }
      const double mean_m = sm / n, mean_v = sv / n;
      double smm = 0.0, smv = 0.0, svv = 0.0;
      for (std::size_t k = 0; k < x_.size(); ++k) {
        const double dm = model_[k][c] - mean_m, dv = v_[k][c] - mean_v;
        smm += dm * dm;
        smv += dm * dv;
        svv += dv * dv;
      }
      // The model is flat over the samples (x₀ far outside them): no step can be fitted.
      if (!(smm > 1e-12 * n)) {
        result.cost = std::numeric_limits<double>::infinity();
        return result;
      }
      result.step[c] = smv / smm;
      result.dark[c] = mean_v - result.step[c] * mean_m;
      const double residual2 = std::max(0.0, svv - smv * smv / smm);
      result.cost += residual2 * inv_scale2_[c];
    }
    return result;
  }

 private:
  const std::vector<double>& x_;
  const std::vector<glm::dvec3>& v_;
  EdgeFilter filter_;
  glm::dvec3 inv_scale2_{0.0};
  std::vector<glm::dvec3> model_;
};

}  // namespace

glm::dvec3 edgeResponse(double x_mm, const EdgeFilter& filter) {
  glm::dvec3 sum(0.0);
  const double extra_variance = std::max(0.0, filter.variance_mm2);
  const double box = std::max(0.0, filter.box_width_mm);
  for (const SkinProfileGaussian& g : skinProfileGaussians()) {
    const double sigma = std::sqrt(g.variance_mm2 + extra_variance);
    const double response =
        box > kMinBoxWidthMm ? boxedNormalCdf(x_mm, sigma, box) : standardNormalCdf(x_mm / sigma);
    sum += g.weight * response;
  }
  return sum;
}

glm::dvec3 edgeResponseCrossingMm(double level, const EdgeFilter& filter) {
  if (!(level > 0.0 && level < 1.0)) {
    throw std::invalid_argument("edgeResponseCrossingMm: level " + std::to_string(level) +
                                " is outside (0, 1)");
  }
  glm::dvec3 crossing(0.0);
  for (int c = 0; c < 3; ++c) {
    // The response is increasing; widen the bracket until it holds the level.
    double lo = -1.0, hi = 1.0;
    while (edgeResponse(lo, filter)[c] > level) lo *= 2.0;
    while (edgeResponse(hi, filter)[c] < level) hi *= 2.0;
    while (hi - lo > 1e-9) {
      const double mid = 0.5 * (lo + hi);
      (edgeResponse(mid, filter)[c] < level ? lo : hi) = mid;
    }
    crossing[c] = 0.5 * (lo + hi);
  }
  return crossing;
}

glm::dvec3 edgeWidth1090Mm(const EdgeFilter& filter) {
  return edgeResponseCrossingMm(0.9, filter) - edgeResponseCrossingMm(0.1, filter);
}

EdgeFit fitEdge(const std::vector<double>& x_mm, const std::vector<glm::dvec3>& value,
                const EdgeFilter& filter) {
  if (x_mm.size() != value.size()) {
    throw std::invalid_argument("fitEdge: " + std::to_string(x_mm.size()) + " positions but " +
                                std::to_string(value.size()) + " values");
  }
  if (x_mm.size() < 4) {
    throw std::invalid_argument("fitEdge: " + std::to_string(x_mm.size()) +
                                " samples, at least 4 are needed");
  }
  for (std::size_t k = 0; k < x_mm.size(); ++k) {
    if (!std::isfinite(x_mm[k]) || !std::isfinite(value[k].x) || !std::isfinite(value[k].y) ||
        !std::isfinite(value[k].z)) {
      throw std::invalid_argument("fitEdge: sample " + std::to_string(k) + " is not finite");
    }
  }
  // Sorted by position, for the scan and the crossings.
  std::vector<std::size_t> order(x_mm.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return x_mm[a] < x_mm[b]; });
  std::vector<double> x(order.size());
  std::vector<glm::dvec3> v(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    x[k] = x_mm[order[k]];
    v[k] = value[order[k]];
  }

  EdgeObjective objective(x, v, filter);
  // Scan for the basin, then golden-section search inside the scan's neighbouring steps.
  constexpr int kScanSteps = 512;
  const double x_min = x.front(), x_max = x.back();
  const double scan_step = (x_max - x_min) / kScanSteps;
  double best_x = x_min;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int s = 0; s <= kScanSteps; ++s) {
    const double trial = x_min + scan_step * s;
    const double cost = objective.fit(trial).cost;
    if (cost < best_cost) {
      best_cost = cost;
      best_x = trial;
    }
  }
  if (!std::isfinite(best_cost)) {
    throw std::invalid_argument("fitEdge: the samples span no edge (" + std::to_string(x_min) +
                                " to " + std::to_string(x_max) + " mm)");
  }
  constexpr double kGolden = 0.61803398874989484820;
  double a = best_x - scan_step, b = best_x + scan_step;
  double c1 = b - kGolden * (b - a), c2 = a + kGolden * (b - a);
  double f1 = objective.fit(c1).cost, f2 = objective.fit(c2).cost;
  while (b - a > 1e-6) {
    if (f1 < f2) {
      b = c2;
      c2 = c1;
      f2 = f1;
      c1 = b - kGolden * (b - a);
      f1 = objective.fit(c1).cost;
    } else {
      a = c1;
      c1 = c2;
      f1 = f2;
      c2 = a + kGolden * (b - a);
      f2 = objective.fit(c2).cost;
    }
  }
  double edge = 0.5 * (a + b);
  if (objective.fit(edge).cost > best_cost) edge = best_x;
  const LevelFit levels = objective.fit(edge);

  EdgeFit fit;
  fit.edge_mm = edge;
  fit.dark = levels.dark;
  fit.lit = levels.dark + levels.step;
  fit.model_width_mm = edgeWidth1090Mm(filter);
  const auto first_at_or_after = std::lower_bound(x.begin(), x.end(), edge) - x.begin();
  const auto start = static_cast<std::ptrdiff_t>(first_at_or_after);
  const auto count = static_cast<std::ptrdiff_t>(x.size());
  for (int c = 0; c < 3; ++c) {
    const auto normalised = [&](std::ptrdiff_t k) {
      return (v[static_cast<std::size_t>(k)][c] - levels.dark[c]) / levels.step[c];
    };
    const auto at = [&](std::ptrdiff_t k) { return x[static_cast<std::size_t>(k)]; };
    // Where the data crosses `level` between samples k and k + 1, by linear interpolation.
    const auto crossing = [&](std::ptrdiff_t k, double level) {
      const double n0 = normalised(k), n1 = normalised(k + 1);
      return at(k) + (level - n0) / (n1 - n0) * (at(k + 1) - at(k));
    };
    double x10 = std::numeric_limits<double>::quiet_NaN(), x90 = x10;
    for (std::ptrdiff_t k = std::min(start, count - 1) - 1; k >= 0; --k) {
      if (normalised(k) <= 0.1 && normalised(k + 1) > 0.1) {
        x10 = crossing(k, 0.1);
        break;
      }
    }
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(start - 1, 0); k + 1 < count; ++k) {
      if (normalised(k) < 0.9 && normalised(k + 1) >= 0.9) {
        x90 = crossing(k, 0.9);
        break;
      }
    }
    fit.width_mm[c] = x90 - x10;

    double worst = 0.0, worst_at = 0.0;
    std::size_t outside = 0;
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      const double offset = at(k) - edge;
      if (std::abs(offset) <= kEdgeCoreHalfWidthMm) continue;
      ++outside;
      const double deviation = std::abs(normalised(k) - edgeResponse(offset, filter)[c]);
      if (deviation > worst) {
        worst = deviation;
        worst_at = offset;
      }
    }
    fit.max_deviation_percent[c] = 100.0 * worst;
    fit.max_deviation_at_mm[c] = worst_at;
    fit.samples_outside_core = outside;
  }
  return fit;
}

}  // namespace skin
