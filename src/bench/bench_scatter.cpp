#include "bench/bench_scatter.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "reference/edge_response.hpp"
#include "reference/image_metrics.hpp"
#include "reference/pixel_rays.hpp"
#include "reference/texture_space_profile.hpp"
#include "scene/skin_profile.hpp"
#include "scene/slab_scene.hpp"

namespace skin {
namespace {

constexpr double kSlabViewHalfWidthM = 0.030;  // the reference strip sees ±30 mm across the edge
constexpr double kSlabReferenceSpacingMm = 0.15;
constexpr double kSlabReferenceCutoffSigmas = 4.0;

ChannelValues toChannels(const glm::dvec3& v) {
  return {v.r, v.g, v.b};
}
ChannelValues toChannels(const std::array<double, 3>& v) {
  return {v[0], v[1], v[2]};
}

// Irradiance samples across the slab's edge from a linear RGB image (3 floats per pixel, row
// 0 at the top): the middle band of rows, where the edge crosses every row.
void screenEdgeSamples(const std::vector<float>& rgb, int width, int height, const Camera& camera,
                       const SlabEdgeGeometry& geometry, std::vector<double>* x_mm,
                       std::vector<glm::dvec3>* values) {
  const PixelRays rays(camera, width, height);
  const int band = height / 24;
  for (int row = height / 2 - band; row <= height / 2 + band; ++row) {
    if (row < 0 || row >= height) continue;
    for (int x = 0; x < width; ++x) {
      const auto hit = rays.onPlane(x, row, geometry.centre_m, geometry.normal);
      if (!hit) continue;
      const std::size_t i = (static_cast<std::size_t>(row) * width + x) * 3;
      const glm::dvec3 v(rgb[i], rgb[i + 1], rgb[i + 2]);
      if (!std::isfinite(v.r) || !std::isfinite(v.g) || !std::isfinite(v.b)) continue;
      x_mm->push_back(slabAcrossEdgeMm(geometry, *hit));
      values->push_back(v);
    }
  }
}

// The same from the combined light map (RGBA, alpha = coverage, row 0 = v = 0) at texel
// centres: the middle band of texel rows of the slab's chart.
void textureEdgeSamples(const std::vector<float>& rgba, int size, const SlabEdgeGeometry& geometry,
                        std::vector<double>* x_mm, std::vector<glm::dvec3>* values) {
  const double v_mid = 0.5 * (geometry.uv_min.y + geometry.uv_max.y);
  const int y_mid = static_cast<int>(std::floor(v_mid * size));
  const int band = std::max(1, size / 64);
  for (int y = y_mid - band; y <= y_mid + band; ++y) {
    if (y < 0 || y >= size) continue;
    for (int x = 0; x < size; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * size + x) * 4;
      if (!(rgba[i + 3] >= 0.5f)) continue;  // off the chart
      const glm::dvec2 uv((x + 0.5) / size, (y + 0.5) / size);
      const double lo_u = std::min(geometry.uv_min.x, geometry.uv_max.x);
      const double hi_u = std::max(geometry.uv_min.x, geometry.uv_max.x);
      if (uv.x < lo_u || uv.x > hi_u) continue;  // the dilation ring
      const glm::dvec3 v(rgba[i] / rgba[i + 3], rgba[i + 1] / rgba[i + 3],
                         rgba[i + 2] / rgba[i + 3]);
      if (!std::isfinite(v.r) || !std::isfinite(v.g) || !std::isfinite(v.b)) continue;
      x_mm->push_back(slabAcrossEdgeMmFromUv(geometry, uv));
      values->push_back(v);
    }
  }
}

// The width across the edge, in mm, of the box the shadow map's bilinear PCF applies: one
// shadow texel, as the lookup moves along `across` on the slab. (The slab's edge runs along
// the shadow map's texel rows, so the ramp is one texel wide, not a diagonal's.)
double pcfBoxWidthMm(const ShadowVisibilityMap& shadow, const glm::dvec3& across) {
  const glm::dmat4& m = shadow.world_to_shadow;
  // Row 0 of the (affine, orthographic) map: how shadow s changes per metre of world motion.
  const glm::dvec3 ds_dworld(m[0][0], m[1][0], m[2][0]);
  const glm::dvec3 dt_dworld(m[0][1], m[1][1], m[2][1]);
  const double per_m =
      std::max(std::abs(glm::dot(ds_dworld, across)), std::abs(glm::dot(dt_dworld, across)));
  if (!(per_m > 0.0) || shadow.size <= 0) return 0.0;
  return 1e3 / (shadow.size * per_m);
}

}  // namespace

std::shared_ptr<const ShadowVisibilityMap> gpuShadowVisibility(const Renderer& renderer) {
  std::optional<Renderer::ShadowReadback> readback = renderer.shadowMapReadback();
  if (!readback) return nullptr;
  auto map = std::make_shared<ShadowVisibilityMap>();
  map->light = readback->light;
  map->world_to_shadow = readback->world_to_shadow;
  map->size = readback->size;
  map->depth = std::move(readback->depth);
  map->normal_offset_m = readback->normal_offset_m;
  if (!readback->hair_opacity_rgb.empty()) {
    map->hair_size = readback->size;
    map->hair_opacity_rgb = std::move(readback->hair_opacity_rgb);
  }
  return map;
}

AccuracyProbe::AccuracyProbe(const GlCapabilities& caps, const Scene& head,
                             const ReferenceOptions& reference,
                             std::function<void(const std::string&)> on_message)
    : caps_(caps),
      head_(head),
      slab_(makeSlabScene()),
      reference_(reference),
      on_message_(std::move(on_message)) {
  reference_.diffuse_only = true;
  reference_.gpu_visibility = nullptr;
}

const AccuracyProbe::Baseline& AccuracyProbe::baselineFor(const RenderSettings& settings) {
  const auto key = std::make_tuple(settings.shadow_map_size, settings.hair_shadows);
  if (auto it = baselines_.find(key); it != baselines_.end()) return it->second;
  RenderSettings plain = settings;
  plain.technique = Technique::kPlain;
  Renderer renderer(caps_, head_, plain);
  renderer.renderFrame();
  Baseline baseline;
  baseline.gpu_plain = renderer.finalImageLinear(true);
  ReferenceOptions o = reference_;
  o.gpu_visibility = gpuShadowVisibility(renderer);
  if (on_message_) {
    on_message_("reference on the GPU's visibility (shadow map " +
                std::to_string(settings.shadow_map_size) + (settings.hair_shadows ? ", hair" : "") +
                "), with and without scattering");
  }
  baseline.ref = renderReference(head_, o);
  o.scatter = false;
  baseline.ref_noscatter = renderReference(head_, o);
  baseline.sheet_mask = baseline.ref.mask;
  for (std::uint8_t& m : baseline.sheet_mask) m = m == kMaskSkin ? 1 : 0;
  return baselines_.emplace(key, std::move(baseline)).first->second;
}

void AccuracyProbe::measureHead(Renderer& renderer, const RenderSettings& settings, BenchRow* row) {
  const Baseline& baseline = baselineFor(settings);
  const std::vector<float> gpu = renderer.finalImageLinear(true);
  const ScatterErrors e = scatterErrors(gpu, baseline.gpu_plain, baseline.ref.linear_rgb,
                                        baseline.ref_noscatter.linear_rgb, reference_.width,
                                        reference_.height, baseline.ref.mask);
  row->scatter_error = toChannels(e.error);
  row->scatter_error_sheet =
      toChannels(scatterErrors(gpu, baseline.gpu_plain, baseline.ref.linear_rgb,
                               baseline.ref_noscatter.linear_rgb, reference_.width,
                               reference_.height, baseline.sheet_mask)
                     .error);
  row->scatter_denominator = toChannels(e.denominator_rms);
  row->scatter_error_mean = e.mean;

  if (!renderer.plan().has(PassKind::kBlur)) return;
  // One more frame, keeping the unblurred light map (a read-back inside the frame: untimed).
  renderer.keepUnblurredLightMap(true);
  renderer.renderFrame();
  renderer.keepUnblurredLightMap(false);
  const std::vector<float>& unblurred = renderer.unblurredLightMapLinear();
  const std::vector<float> combined = renderer.lightMapLinear();
  const Renderer::StretchReadback stretch = renderer.stretchMapDecoded();
  const int size = renderer.plan().light_map_size;
  if (unblurred.empty() || stretch.size != size) return;
  LightMapTexels light;
  light.size = size;
  const std::size_t texels = static_cast<std::size_t>(size) * size;
  light.rgb.resize(3 * texels);
  light.coverage.resize(texels);
  std::vector<float> gpu_combined(3 * texels);
  for (std::size_t i = 0; i < texels; ++i) {
    const float a = unblurred[4 * i + 3];
    const float b = combined[4 * i + 3];
    light.coverage[i] = a;
    for (int c = 0; c < 3; ++c) {
      light.rgb[3 * i + c] = a > 0.0f ? unblurred[4 * i + c] / a : 0.0f;
      gpu_combined[3 * i + c] = b > 0.0f ? combined[4 * i + c] / b : 0.0f;
    }
  }
  const std::vector<float> cpu = applySkinProfileInTextureSpace(
      light, stretch.mm_per_texel_uv, stretch.coverage, renderer.kernelMultiplierPerTexel());
  const BlurErrors blur = blurError(cpu, gpu_combined, chartTexels(light, stretch.coverage));
  row->blur_error = toChannels(blur.relative_l2);
}

void AccuracyProbe::measureSlab(const RenderSettings& given, BenchRow* row) {
  RenderSettings settings = given;
  settings.diffuse_only = true;
  Renderer renderer(caps_, slab_, settings);
  renderer.renderFrame();
  const SlabEdgeGeometry geometry = slabEdgeGeometry();
  const std::shared_ptr<const ShadowVisibilityMap> shadow = gpuShadowVisibility(renderer);
  EdgeFilter texture_filter;
  if (shadow) texture_filter.box_width_mm = pcfBoxWidthMm(*shadow, geometry.across);
  EdgeFilter screen_filter = texture_filter;
  const int size = renderer.plan().light_map_size;
  if (size > 0) {
    // The final pass reads the light map bilinearly: a tent one texel each side, variance
    // texel² / 6 along the edge's normal.
    const double texel_mm =
        geometry.size_mm / (std::abs(geometry.uv_max.x - geometry.uv_min.x) * size);
    screen_filter.variance_mm2 = texel_mm * texel_mm / 6.0;
  }
  std::vector<double> x_mm;
  std::vector<glm::dvec3> values;
  screenEdgeSamples(renderer.finalImageLinear(true), settings.width, settings.height, slab_.camera,
                    geometry, &x_mm, &values);
  if (x_mm.size() >= 4) {
    const EdgeFit fit = fitEdge(x_mm, values, screen_filter);
    row->edge_error = toChannels(fit.max_deviation_percent);
    row->edge_width_mm = toChannels(fit.width_mm);
  }
  if (size == 0) return;
  x_mm.clear();
  values.clear();
  textureEdgeSamples(renderer.lightMapLinear(), size, geometry, &x_mm, &values);
  if (x_mm.size() >= 4) {
    const EdgeFit fit = fitEdge(x_mm, values, texture_filter);
    row->edge_error_texture = toChannels(fit.max_deviation_percent);
    row->edge_width_texture_mm = toChannels(fit.width_mm);
  }
}

void AccuracyProbe::measureReferenceEdge(BenchReport* report) {
  report->edge_width_model_mm = toChannels(edgeWidth1090Mm());
  // A strip two pixels high across the edge, at the bench's width and the slab's ±30 mm: the
  // reference's cost is its per-pixel gathers, and one row across the edge is the measure.
  // Spacing and cutoff from tests/test_slab_scene.cpp's study: at the head's 0.3 mm and 3σ the
  // reference itself is 0.76% off in green (the spacing quantises the step), at 0.15 mm and 4σ
  // 0.07 / 0.19 / 0.15%.
  Scene strip = slab_;
  const int width = reference_.width, height = 2;
  const double distance_m = glm::length(glm::dvec3(strip.camera.position - strip.camera.target));
  const double half_height_m = kSlabViewHalfWidthM * height / width;
  strip.camera.vertical_fov_deg =
      static_cast<float>(glm::degrees(2.0 * std::atan(half_height_m / distance_m)));
  ReferenceOptions o = reference_;
  o.width = width;
  o.height = height;
  o.sample_spacing_mm = kSlabReferenceSpacingMm;
  o.cutoff_sigmas = kSlabReferenceCutoffSigmas;
  const ReferenceImage reference = renderReference(strip, o);
  std::vector<double> x_mm;
  std::vector<glm::dvec3> values;
  screenEdgeSamples(reference.linear_rgb, reference.width, reference.height, strip.camera,
                    slabEdgeGeometry(), &x_mm, &values);
  if (x_mm.size() < 4) return;
  report->reference_edge_error = toChannels(fitEdge(x_mm, values).max_deviation_percent);
}

}  // namespace skin
