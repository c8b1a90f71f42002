#include "bench/temporal_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "reference/reference_scene.hpp"

namespace skin {
namespace {

// Per pixel: 1 where the closest opaque hit at the centre is skin with < 2% hair in front.
std::vector<std::uint8_t> skinAtCentres(const ReferenceScene& traced, const Scene& scene,
                                        const Camera& camera, int width, int height) {
  // The reference renderer's primary rays: near plane to far plane, through pixel centres.
  const glm::dvec3 eye(camera.position);
  const glm::dmat4 view = glm::lookAt(eye, glm::dvec3(camera.target), glm::dvec3(camera.up));
  const glm::dmat4 projection =
      glm::perspective(glm::radians(static_cast<double>(camera.vertical_fov_deg)),
                       static_cast<double>(width) / height, static_cast<double>(camera.near_m),
                       static_cast<double>(camera.far_m));
  const glm::dmat4 clip_to_world = glm::inverse(projection * view);
  std::vector<std::uint8_t> skin(static_cast<std::size_t>(width) * height, 0);
  for (int row = 0; row < height; ++row) {
    for (int x = 0; x < width; ++x) {
      const double ndc_x = (x + 0.5) / width * 2.0 - 1.0;
      const double ndc_y = 1.0 - (row + 0.5) / height * 2.0;
      const glm::dvec4 n = clip_to_world * glm::dvec4(ndc_x, ndc_y, -1.0, 1.0);
      const glm::dvec4 f = clip_to_world * glm::dvec4(ndc_x, ndc_y, 1.0, 1.0);
      Ray ray;
      ray.origin = glm::dvec3(n) / n.w;
      ray.direction = glm::dvec3(f) / f.w - ray.origin;
      ray.t_min = 0.0;
      ray.t_max = 1.0;
      const std::optional<SurfaceHit> hit = traced.trace(ray, true);
      if (!hit || scene.objects[hit->object].role != MeshRole::kSkin) continue;
      ray.t_max = hit->t;
      double transmitted = 1.0;
      for (const HairLayer& layer : traced.hairLayers(ray)) {
        transmitted *= 1.0 - std::clamp(layer.color.a, 0.0, 1.0);
      }
      if (transmitted >= 0.98) skin[static_cast<std::size_t>(row) * width + x] = 1;
    }
  }
  return skin;
}

}  // namespace

std::vector<std::vector<std::uint8_t>> skinPixelMasks(const Scene& scene,
                                                      const std::vector<Camera>& cameras, int width,
                                                      int height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("skin mask: size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is empty");
  }
  const ReferenceScene traced(scene);
  std::vector<std::vector<std::uint8_t>> masks;
  for (const Camera& camera : cameras) {
    const std::vector<std::uint8_t> centre = skinAtCentres(traced, scene, camera, width, height);
    std::vector<std::uint8_t> mask(centre.size(), 0);
    for (int row = 1; row + 1 < height; ++row) {
      for (int x = 1; x + 1 < width; ++x) {
        const std::size_t i = static_cast<std::size_t>(row) * width + x;
        mask[i] =
            centre[i] && centre[i - 1] && centre[i + 1] && centre[i - width] && centre[i + width];
      }
    }
    masks.push_back(std::move(mask));
  }
  return masks;
}

TemporalErrors temporalErrors(const std::vector<std::vector<float>>& test,
                              const std::vector<std::vector<float>>& reference,
                              const std::vector<std::vector<std::uint8_t>>& masks, int width,
                              int height) {
  const std::size_t pixels = static_cast<std::size_t>(std::max(width, 0)) * std::max(height, 0);
  if (test.size() != reference.size() || test.size() < 2) {
    throw std::invalid_argument("temporal errors: " + std::to_string(test.size()) +
                                " test frames against " + std::to_string(reference.size()) +
                                " reference frames (at least 2 each, as many)");
  }
  if (masks.size() != 1 && masks.size() != test.size()) {
    throw std::invalid_argument("temporal errors: " + std::to_string(masks.size()) + " masks for " +
                                std::to_string(test.size()) + " frames");
  }
  for (std::size_t k = 0; k < test.size(); ++k) {
    if (test[k].size() != 3 * pixels || reference[k].size() != 3 * pixels) {
      throw std::invalid_argument("temporal errors: frame " + std::to_string(k) + " is not " +
                                  std::to_string(width) + "x" + std::to_string(height) +
                                  " linear RGB");
    }
  }
  for (const auto& mask : masks) {
    if (mask.size() != pixels) {
      throw std::invalid_argument("temporal errors: a mask is not " + std::to_string(width) + "x" +
                                  std::to_string(height));
    }
  }
  const auto maskOf = [&](std::size_t k) -> const std::vector<std::uint8_t>& {
    return masks.size() == 1 ? masks[0] : masks[k];
  };

  TemporalErrors result;
  result.pairs = static_cast<int>(test.size()) - 1;
  std::array<std::vector<double>, 3> deviations;  // |ΔΔ| per channel
  std::array<double, 3> sum_sq{}, motion_sq{}, radiance{};
  for (std::size_t k = 0; k + 1 < test.size(); ++k) {
    const auto& m0 = maskOf(k);
    const auto& m1 = maskOf(k + 1);
    for (std::size_t i = 0; i < pixels; ++i) {
      if (!m0[i] || !m1[i]) continue;
      bool finite = true;
      for (int c = 0; c < 3; ++c) {
        const std::size_t j = 3 * i + c;
        finite = finite && std::isfinite(test[k][j]) && std::isfinite(test[k + 1][j]) &&
                 std::isfinite(reference[k][j]) && std::isfinite(reference[k + 1][j]);
      }
      if (!finite) continue;
      ++result.samples;
      for (int c = 0; c < 3; ++c) {
        const std::size_t j = 3 * i + c;
        const double test_change = static_cast<double>(test[k + 1][j]) - test[k][j];
        const double reference_change = static_cast<double>(reference[k + 1][j]) - reference[k][j];
        const double unexplained = test_change - reference_change;
        sum_sq[c] += unexplained * unexplained;
        motion_sq[c] += reference_change * reference_change;
        // Both frames of the pair: every frame but the first and last counts twice, as it
        // enters two pairs.
        radiance[c] += 0.5 * (static_cast<double>(test[k][j]) + test[k + 1][j]);
        deviations[c].push_back(std::abs(unexplained));
      }
    }
  }
  std::array<double, 3> flicker_sq{}, test_flicker_sq{}, reference_flicker_sq{};
  std::size_t triples = 0;
  for (std::size_t k = 1; k + 1 < test.size(); ++k) {
    const auto& m0 = maskOf(k - 1);
    const auto& m1 = maskOf(k);
    const auto& m2 = maskOf(k + 1);
    for (std::size_t i = 0; i < pixels; ++i) {
      if (!m0[i] || !m1[i] || !m2[i]) continue;
      std::array<double, 3> test_flicker{}, reference_flicker{};
      bool finite = true;
      for (int c = 0; c < 3; ++c) {
        const std::size_t j = 3 * i + c;
        test_flicker[c] = static_cast<double>(test[k + 1][j]) - 2.0 * test[k][j] + test[k - 1][j];
        reference_flicker[c] =
            static_cast<double>(reference[k + 1][j]) - 2.0 * reference[k][j] + reference[k - 1][j];
        finite = finite && std::isfinite(test_flicker[c]) && std::isfinite(reference_flicker[c]);
      }
      if (!finite) continue;
      ++triples;
      for (int c = 0; c < 3; ++c) {
        const double flicker = test_flicker[c] - reference_flicker[c];
        flicker_sq[c] += flicker * flicker;
        test_flicker_sq[c] += test_flicker[c] * test_flicker[c];
        reference_flicker_sq[c] += reference_flicker[c] * reference_flicker[c];
      }
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int c = 0; c < 3; ++c) {
    if (result.samples == 0) {
      result.rms_relative[c] = result.p99_relative[c] = result.motion_rms_relative[c] = nan;
      result.flicker_rms_relative[c] = result.test_flicker_rms_relative[c] = nan;
      result.reference_flicker_rms_relative[c] = nan;
      result.mean_radiance[c] = nan;
      continue;
    }
    const double n = static_cast<double>(result.samples);
    const double mean = radiance[c] / n;
    result.mean_radiance[c] = mean;
    std::vector<double>& d = deviations[c];
    const std::size_t at = std::min(d.size() - 1, static_cast<std::size_t>(0.99 * d.size()));
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(at), d.end());
    result.rms_relative[c] = std::sqrt(sum_sq[c] / n) / mean;
    result.p99_relative[c] = d[at] / mean;
    result.motion_rms_relative[c] = std::sqrt(motion_sq[c] / n) / mean;
    result.flicker_rms_relative[c] =
        triples > 0 ? std::sqrt(flicker_sq[c] / static_cast<double>(triples)) / mean : nan;
    result.test_flicker_rms_relative[c] =
        triples > 0 ? std::sqrt(test_flicker_sq[c] / static_cast<double>(triples)) / mean : nan;
    result.reference_flicker_rms_relative[c] =
        triples > 0 ? std::sqrt(reference_flicker_sq[c] / static_cast<double>(triples)) / mean
                    : nan;
  }
  return result;
}

}  // namespace skin
