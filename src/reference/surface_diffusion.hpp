// Subsurface diffusion over the surface itself (object space, distances between surface
// points), the ground truth the texture-space blur approximates:
//
//   M(p) = Σ_i w_i · [ Σ_q E(q) G(v_i, |p − q|) A_q ] / [ Σ_q G(v_i, |p − q|) A_q ]
//
// over surface samples q with irradiance E(q) and area A_q, for the six Gaussians of
// skinProfileGaussians(). What is approximated, and why it stays a faithful reference:
// - Gaussians with variance <= delta_variance_mm2 are treated as a delta: their weight applies
//   E(p) itself. By default that is only the narrowest (σ = 0.08 mm), far below a pixel of the
//   default head at 800x480 (~0.6 mm) and below any affordable sample spacing; the delta is its
//   exact limit, where sampling it at 0.3 mm would alias.
// - The other Gaussians are gathered over samples within cutoff_sigmas · σ_i (3σ holds 98.9%
//   of a 2-D Gaussian), from a uniform hash grid with cells as large as the widest cutoff.
// - Each Gaussian is normalised by the kernel weight actually found. On a flat, densely sampled
//   surface that sum is 1 (minus the 1.1% cutoff tail), so this is the profile convolution
//   itself; where the surface curves or ends within a few mm (ears, nose, a mesh border) it
//   keeps a constant irradiance constant instead of darkening those places, so the profile
//   redistributes light and neither creates nor destroys it.
// - Distances are straight-line (Euclidean) between surface points, not geodesic: light reaches
//   through thin parts such as ears, which is what diffusion through the volume does.
// - A kernel-size multiplier m at p (the material's kernel-size map, as the GPU's blur scales
//   every radius by it) scales the profile: each Gaussian's variance times m², the delta test
//   on the scaled variance, distances unchanged. The grid keeps the cell size of m = 1 and
//   searches as many cells around p as the scaled cutoff needs.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

namespace skin {

struct DiffusionSample {
  glm::dvec3 position_mm{0.0};
  double area_mm2 = 0.0;
  glm::dvec3 irradiance{0.0};
};

struct DiffusionOptions {
  double cutoff_sigmas = 3.0;
  double delta_variance_mm2 = 0.01;  // Gaussians at most this wide act as a delta
  double max_multiplier = 1.0;       // the largest kernel-size multiplier diffusedIrradiance gets
};

// Where to put samples on one triangle: each side is cut into k = ceil(sqrt(area) / spacing)
// pieces, giving k² congruent sub-triangles with one sample at each centroid, so the samples
// are stratified, regular, and carry equal shares of the area.
struct TrianglePoint {
  double u = 0.0;  // barycentric weight of vertex b
  double v = 0.0;  // barycentric weight of vertex c
  double area = 0.0;
};
void placeTriangleSamples(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                          double spacing, std::vector<TrianglePoint>& out);

class SurfaceDiffusion {
 public:
  explicit SurfaceDiffusion(const std::vector<DiffusionSample>& samples,
                            const DiffusionOptions& options = {});

  // M(p) for a surface point p whose own irradiance is `irradiance_at_p`, with the profile
  // scaled by the kernel-size multiplier `multiplier` (clamped to [0, max_multiplier]).
  glm::dvec3 diffusedIrradiance(const glm::dvec3& p_mm, const glm::dvec3& irradiance_at_p,
                                double multiplier = 1.0) const;

  std::size_t sampleCount() const { return samples_.size(); }
  // The summed RGB weight of the Gaussians treated as a delta at multiplier 1.
  const glm::dvec3& deltaWeight() const { return delta_weight_; }
  double cellSizeMm() const { return cell_mm_; }

 private:
  // A Gaussian wide enough at max_multiplier to be gathered.
  struct WideGaussian {
    double variance_mm2;
    double cutoff_sigmas2_variance_mm2;  // cutoff² at multiplier 1
    glm::dvec3 weight;
  };
  struct PackedSample {
    glm::dvec3 position;
    double area;
    glm::dvec3 area_irradiance;  // A_q · E(q)
  };
  struct CellRange {
    std::uint32_t begin, end;
  };
  std::uint64_t cellKey(const glm::dvec3& p) const;

  std::vector<WideGaussian> wide_;
  glm::dvec3 delta_weight_{0.0};
  glm::dvec3 always_delta_weight_{0.0};  // the Gaussians a delta even at max_multiplier
  double delta_variance_mm2_ = 0.01;
  double max_multiplier_ = 1.0;
  double cell_mm_ = 1.0;
  std::vector<PackedSample> samples_;  // sorted by cell
  std::unordered_map<std::uint64_t, CellRange> cells_;
};

}  // namespace skin
