#include "reference/surface_diffusion.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>
#include <type_traits>

#include "scene/skin_profile.hpp"

namespace skin {
namespace {

std::uint64_t packCell(std::int64_t x, std::int64_t y, std::int64_t z) {
  // 21 bits per axis: cells wrap after ~2M cells (16 km at 8 mm), and a wrapped cell only adds
  // candidates that the distance test then rejects.
  constexpr std::uint64_t kMask = (1u << 21) - 1;
  return ((static_cast<std::uint64_t>(x) & kMask) << 42) |
         ((static_cast<std::uint64_t>(y) & kMask) << 21) | (static_cast<std::uint64_t>(z) & kMask);
}

}  // namespace

void placeTriangleSamples(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                          double spacing, std::vector<TrianglePoint>& out) {
  const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
  if (!(area > 0.0) || !std::isfinite(area)) return;
  const double pieces = std::ceil(std::sqrt(area) / spacing);
  const int k = static_cast<int>(std::clamp(pieces, 1.0, 4096.0));
  const double share = area / (static_cast<double>(k) * k);
  const double inv = 1.0 / k;
  // Grid point (i, j) sits at barycentrics (u, v) = (i / k, j / k).
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i + j < k; ++i) {
      // Upright sub-triangle (i, j), (i + 1, j), (i, j + 1).
      out.push_back({(i + 1.0 / 3.0) * inv, (j + 1.0 / 3.0) * inv, share});
      // Inverted one (i + 1, j), (i, j + 1), (i + 1, j + 1), where it exists.
      if (i + j + 1 < k) out.push_back({(i + 2.0 / 3.0) * inv, (j + 2.0 / 3.0) * inv, share});
    }
  }
}

SurfaceDiffusion::SurfaceDiffusion(const std::vector<DiffusionSample>& samples,
                                   const DiffusionOptions& options)
    : delta_variance_mm2_(options.delta_variance_mm2),
      max_multiplier_(std::max(options.max_multiplier, 0.0)) {
  const double max_m2 = max_multiplier_ * max_multiplier_;
  double max_cutoff = 0.0, max_cutoff_at_max = 0.0;
  for (const SkinProfileGaussian& g : skinProfileGaussians()) {
    if (g.variance_mm2 <= options.delta_variance_mm2) delta_weight_ += g.weight;
    if (g.variance_mm2 * max_m2 <= options.delta_variance_mm2) {
      always_delta_weight_ += g.weight;
      continue;
    }
    const double cutoff = options.cutoff_sigmas * std::sqrt(g.variance_mm2);
    // The 1 / (2πv) normalisation cancels in the weight-normalised gather.
    wide_.push_back({g.variance_mm2, cutoff * cutoff, g.weight});
    if (g.variance_mm2 > options.delta_variance_mm2) max_cutoff = std::max(max_cutoff, cutoff);
    max_cutoff_at_max = std::max(max_cutoff_at_max, cutoff);
  }
  // Cells as large as the widest cutoff at multiplier 1 (27 cells cover it); larger multipliers
  // search further out. Only Gaussians wide above m = 1: the widest of them.
  cell_mm_ = std::max(max_cutoff > 0.0 ? max_cutoff : max_cutoff_at_max, 1e-6);
  if (wide_.empty()) return;

  std::vector<std::uint64_t> keys(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) keys[i] = cellKey(samples[i].position_mm);
  std::vector<std::uint32_t> order(samples.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t x, std::uint32_t y) { return keys[x] < keys[y]; });
  samples_.reserve(samples.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const DiffusionSample& s = samples[order[i]];
    samples_.push_back({s.position_mm, s.area_mm2, s.area_mm2 * s.irradiance});
    const std::uint64_t key = keys[order[i]];
    auto [it, inserted] = cells_.try_emplace(key, CellRange{static_cast<std::uint32_t>(i), 0});
    it->second.end = static_cast<std::uint32_t>(i + 1);
  }
}

std::uint64_t SurfaceDiffusion::cellKey(const glm::dvec3& p) const {
  const glm::dvec3 c = glm::floor(p / cell_mm_);
  return packCell(static_cast<std::int64_t>(c.x), static_cast<std::int64_t>(c.y),
                  static_cast<std::int64_t>(c.z));
}

glm::dvec3 SurfaceDiffusion::diffusedIrradiance(const glm::dvec3& p_mm,
                                                const glm::dvec3& irradiance_at_p,
                                                double multiplier) const {
  const double m = std::isfinite(multiplier) ? std::clamp(multiplier, 0.0, max_multiplier_) : 1.0;
  const double m2 = m * m;
  glm::dvec3 result = always_delta_weight_ * irradiance_at_p;
  // The profile at this multiplier: the Gaussians still wide, with their scaled variances.
  constexpr std::size_t kMaxWide = 8;
  static_assert(std::tuple_size_v<std::decay_t<decltype(skinProfileGaussians())>> <= kMaxWide);
  double inv_two_variance[kMaxWide], cutoff2_mm2[kMaxWide];
  glm::dvec3 weight[kMaxWide];
  std::size_t n = 0;
  double max_cutoff2_mm2 = 0.0;
  for (const WideGaussian& g : wide_) {
    if (g.variance_mm2 * m2 <= delta_variance_mm2_) {
      result += g.weight * irradiance_at_p;
      continue;
    }
    inv_two_variance[n] = 1.0 / (2.0 * g.variance_mm2 * m2);
    cutoff2_mm2[n] = g.cutoff_sigmas2_variance_mm2 * m2;
    weight[n] = g.weight;
    max_cutoff2_mm2 = std::max(max_cutoff2_mm2, cutoff2_mm2[n]);
    ++n;
  }
  if (n == 0) return result;
  glm::dvec3 sum_e[kMaxWide];
  double sum_w[kMaxWide];
  for (std::size_t k = 0; k < n; ++k) {
    sum_e[k] = glm::dvec3(0.0);
    sum_w[k] = 0.0;
  }
  const glm::dvec3 c = glm::floor(p_mm / cell_mm_);
  const auto cx = static_cast<std::int64_t>(c.x);
  const auto cy = static_cast<std::int64_t>(c.y);
  const auto cz = static_cast<std::int64_t>(c.z);
  // Cells within the cutoff of p's cell: one ring at m <= 1, two at m <= 2.
  // (Less a rounding margin, so m = 1 stays one ring.)
  const auto reach =
      static_cast<std::int64_t>(std::ceil(std::sqrt(max_cutoff2_mm2) / cell_mm_ - 1e-9));
  for (std::int64_t dz = -reach; dz <= reach; ++dz) {
    for (std::int64_t dy = -reach; dy <= reach; ++dy) {
      for (std::int64_t dx = -reach; dx <= reach; ++dx) {
        const auto it = cells_.find(packCell(cx + dx, cy + dy, cz + dz));
        if (it == cells_.end()) continue;
        for (std::uint32_t i = it->second.begin; i < it->second.end; ++i) {
          const PackedSample& s = samples_[i];
          const glm::dvec3 d = s.position - p_mm;
          const double r2 = glm::dot(d, d);
          if (r2 >= max_cutoff2_mm2) continue;
          for (std::size_t k = 0; k < n; ++k) {
            if (r2 >= cutoff2_mm2[k]) continue;
            const double g = std::exp(-r2 * inv_two_variance[k]);
            sum_e[k] += g * s.area_irradiance;
            sum_w[k] += g * s.area;
          }
        }
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    // No sample within reach (a point off the sampled surface): the Gaussian acts as a delta.
    const glm::dvec3 blurred = sum_w[k] > 0.0 ? sum_e[k] / sum_w[k] : irradiance_at_p;
    result += weight[k] * blurred;
  }
  return result;
}

}  // namespace skin
