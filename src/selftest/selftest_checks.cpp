#include "selftest/selftest_checks.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "base/tone_map.hpp"
#include "gl/texture.hpp"
#include "reference/edge_response.hpp"
#include "reference/pixel_rays.hpp"
#include "reference/shadow_visibility.hpp"
#include "render/camera_rig.hpp"
#include "render/renderer.hpp"
#include "render/view_culling.hpp"
#include "scene/default_head.hpp"
#include "scene/slab_scene.hpp"

namespace skin {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kSphereImage = 128;
constexpr float kSphereRadiusM = 0.015f;
constexpr int kHeadWidth = 200;
constexpr int kHeadHeight = 120;
// Small sizes, so the whole run takes seconds on a CPU rasterizer: the head's light map at most
// the 256² the suite's culling and reuse tests use.
constexpr int kHeadMaxLightMap = 256;
// The slab's edge is rendered with the blur test_bench_accuracy measured its bound with
// (generic-mesa high: 1024², 3 passes × 12 taps), whatever the preset: the bound is on the
// driver's rendering of that blur, and a cheaper preset's fit of the profile is further off
// by design (llvmpipe, 2 passes: red 10.2% wide on rpi5 and rk3588 medium; at 512² green's
// 0.54 mm is 2.4 texels). The shadow map stays the preset's (its filter is modelled), capped
// at 2048² for time.
constexpr int kSlabLightMap = 1024;
constexpr int kSlabBlurPasses = 3;
constexpr int kSlabPoissonTaps = 12;
constexpr int kSlabMaxShadowMap = 2048;

std::string sizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// The nearest hit of a ray with the sphere about the origin, if any.
std::optional<glm::dvec3> hitSphere(const glm::dvec3& origin, const glm::dvec3& direction,
                                    double radius) {
  const double b = glm::dot(origin, direction);
  const double c = glm::dot(origin, origin) - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (!(t > 0.0)) return std::nullopt;
  return origin + t * direction;
}

// Latitude-longitude sphere about the origin, outward normals, counter-clockwise from outside.
Mesh sphereMesh(float radius_m, int rings, int segments) {
  Mesh mesh;
  mesh.name = "selftest sphere";
  const double pi = 3.14159265358979323846;
  for (int r = 0; r <= rings; ++r) {
    const double theta = pi * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2.0 * pi * s / segments;
      const glm::vec3 n(static_cast<float>(std::sin(theta) * std::cos(phi)),
                        static_cast<float>(std::cos(theta)),
                        static_cast<float>(-std::sin(theta) * std::sin(phi)));
      mesh.positions.push_back(radius_m * n);
      mesh.normals.push_back(n);
      mesh.uv0.push_back({static_cast<float>(s) / segments, static_cast<float>(r) / rings});
    }
  }
  const auto at = [&](int r, int s) { return static_cast<std::uint32_t>(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      if (r > 0) mesh.indices.insert(mesh.indices.end(), {at(r, s), at(r + 1, s), at(r, s + 1)});
      if (r + 1 < rings) {
        mesh.indices.insert(mesh.indices.end(), {at(r, s + 1), at(r + 1, s), at(r + 1, s + 1)});
      }
    }
  }
  return mesh;
}

// The renderer's shadow map read back, as the reference layer evaluates it.
std::optional<ShadowVisibilityMap> shadowVisibilityOf(const Renderer& renderer) {
  std::optional<Renderer::ShadowReadback> readback = renderer.shadowMapReadback();
  if (!readback) return std::nullopt;
  ShadowVisibilityMap map;
  map.light = readback->light;
  map.world_to_shadow = readback->world_to_shadow;
  map.size = readback->size;
  map.depth = std::move(readback->depth);
  map.normal_offset_m = readback->normal_offset_m;
  if (!readback->hair_opacity_rgb.empty()) {
    map.hair_size = readback->size;
    map.hair_opacity_rgb = std::move(readback->hair_opacity_rgb);
  }
  return map;
}

// Irradiance across the slab's edge from the combined light map (RGBA, alpha = coverage, row
// 0 = v = 0) at texel centres: the middle band of texel rows of the slab's chart.
void lightMapEdgeSamples(const std::vector<float>& rgba, int size, const SlabEdgeGeometry& geometry,
                         std::vector<double>* x_mm, std::vector<glm::dvec3>* values) {
  const double v_mid = 0.5 * (geometry.uv_min.y + geometry.uv_max.y);
  const int y_mid = static_cast<int>(std::floor(v_mid * size));
  // The slab is uniform along the edge: five rows give the fit every x it needs (the bench
  // takes size / 64 each side, 33 rows at 1024², six times the fit's work for the same widths).
  const int band = 2;
  const double lo_u = std::min(geometry.uv_min.x, geometry.uv_max.x);
  const double hi_u = std::max(geometry.uv_min.x, geometry.uv_max.x);
  for (int y = y_mid - band; y <= y_mid + band; ++y) {
    if (y < 0 || y >= size) continue;
    for (int x = 0; x < size; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * size + x) * 4;
      if (!(rgba[i + 3] >= 0.5f)) continue;  // off the chart
      const glm::dvec2 uv((x + 0.5) / size, (y + 0.5) / size);
      if (uv.x < lo_u || uv.x > hi_u) continue;  // the dilation ring
      const glm::dvec3 v(rgba[i] / rgba[i + 3], rgba[i + 1] / rgba[i + 3],
                         rgba[i + 2] / rgba[i + 3]);
      if (!std::isfinite(v.r) || !std::isfinite(v.g) || !std::isfinite(v.b)) continue;
      x_mm->push_back(slabAcrossEdgeMmFromUv(geometry, uv));
      values->push_back(v);
    }
  }
}

// Where channel c of a sampled increasing curve first crosses `level`, linearly interpolated.
double crossing(const std::vector<double>& x, const std::vector<glm::dvec3>& e, int c,
                double level) {
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    if (e[k][c] < level && e[k + 1][c] >= level) {
      return x[k] + (level - e[k][c]) / (e[k + 1][c] - e[k][c]) * (x[k + 1] - x[k]);
    }
  }
  return kNaN;
}

// The 10–90% width per channel of `response` convolved with the visibility the GPU's lookups
// see across the slab: the light steps as V(x) does, so the scattered light is
// Σ_k ΔV_k · response(x − x_k) over the steps of V sampled finely along `across`.
glm::dvec3 expectedEdgeWidthMm(const ShadowVisibilityMap& shadow, const SlabEdgeGeometry& geometry,
                               const EdgeStepResponse& response) {
  constexpr double kSpanMm = 20.0, kStepMm = 0.005;
  const auto visibility = [&](double x_mm) {
    const glm::dvec3 p = geometry.centre_m + x_mm * 1e-3 * geometry.across +
                         shadow.normal_offset_m * geometry.normal;
    return shadow.transmittance(p).g;
  };
  std::vector<std::pair<double, double>> steps;  // (x_mm midway, ΔV)
  double previous = visibility(-kSpanMm);
  const double dark = previous;
  for (double x = -kSpanMm + kStepMm; x <= kSpanMm + 1e-9; x += kStepMm) {
    const double v = visibility(x);
    if (v != previous) steps.emplace_back(x - 0.5 * kStepMm, v - previous);
    previous = v;
  }
  const double lit = previous;
  if (steps.empty() || !(lit - dark > 0.5)) return glm::dvec3(kNaN);
  std::vector<double> xs;
  std::vector<glm::dvec3> normalised;
  for (double x = -kSpanMm / 2; x <= kSpanMm / 2 + 1e-9; x += 0.01) {
    glm::dvec3 sum(0.0);
    for (const auto& [at, dv] : steps) sum += dv * response(x - at);
    xs.push_back(x);
    normalised.push_back(sum / (lit - dark));
  }
  glm::dvec3 width;
  for (int c = 0; c < 3; ++c) {
    width[c] = crossing(xs, normalised, c, 0.9) - crossing(xs, normalised, c, 0.1);
  }
  return width;
}

struct ByteDifference {
  double mean = kNaN;  // mean |Δ| over every byte
  int above = 0;       // bytes with |Δ| above the threshold
  int max = 0;
};
ByteDifference byteDifference(const std::vector<std::uint8_t>& a,
                              const std::vector<std::uint8_t>& b, int threshold) {
  ByteDifference d;
  if (a.size() != b.size() || a.empty()) return d;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const int delta = std::abs(a[i] - b[i]);
    sum += delta;
    d.above += delta > threshold;
    d.max = std::max(d.max, delta);
  }
  d.mean = sum / static_cast<double>(a.size());
  return d;
}

RenderSettings smallSettings(RenderSettings settings, int max_light_map) {
  settings.width = kHeadWidth;
  settings.height = kHeadHeight;
  settings.light_map_size = std::min(settings.light_map_size, max_light_map);
  return settings;
}
RenderSettings headSettings(const RenderSettings& preset) {
  return smallSettings(preset, kHeadMaxLightMap);
}

void place(Renderer& renderer, double distance_m, double orbit_deg) {
  OrbitCamera orbit;
  orbit.distance_m = distance_m;
  orbit.orbit_deg = orbit_deg;
  renderer.setCamera(orbitCameraAround(renderer.headCenter(), renderer.headRadius(), orbit));
}

}  // namespace

glm::dvec3 lambertDiffuse(const glm::dvec3& normal, const glm::dvec3& albedo,
                          const DirectionalLight& light) {
  const double n_dot_l =
      std::max(0.0, glm::dot(normal, glm::normalize(glm::dvec3(light.direction))));
  return albedo * glm::dvec3(light.color) * static_cast<double>(light.intensity) * n_dot_l;
}

Scene selftestSphereScene() {
  Scene scene;
  scene.name = "selftest sphere";
  SceneObject sphere;
  sphere.mesh = sphereMesh(kSphereRadiusM, 128, 256);
  sphere.role = MeshRole::kSkin;
  sphere.material.base_color_factor = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
  sphere.material.specular_intensity = 0.0f;
  scene.objects = {sphere};
  // From the right and a little above: lit skin, the terminator and the unlit side all in view.
  // A convex ball shadows only itself, which N·L already does: no shadow map.
  DirectionalLight light;
  light.direction = glm::normalize(glm::vec3(1.0f, 0.3f, 0.8f));
  light.intensity = 1.0f;
  light.casts_shadow = false;
  scene.lights = {light};
  scene.camera.position = {0.0f, 0.0f, 0.1f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.vertical_fov_deg = 20.0f;  // the disc spans ~85% of the image
  scene.camera_from_file = true;
  return scene;
}

CheckResult checkLambertSphere(const GlCapabilities& caps, const RenderSettings& preset,
                               const DiffuseFormula& formula) {
  std::string detail = "plain technique, sphere " + sizeText(kSphereImage, kSphereImage);
  // Without float colour attachments the linear image cannot be read back: the 8-bit image
  // against the formula tone-mapped and sRGB-encoded as the final pass writes it, within the
  // 1.01 levels test_ambient_light allows the closed forms it checks that way.
  const bool linear = caps.float_render_targets || caps.half_float_render_targets;
  const Scene scene = selftestSphereScene();
  RenderSettings settings = preset;
  settings.technique = Technique::kPlain;
  settings.diffuse_only = true;
  settings.width = settings.height = kSphereImage;
  Renderer renderer(caps, scene, settings);
  renderer.renderFrame();
  const std::vector<float> gpu_linear =
      linear ? renderer.finalImageLinear(true) : std::vector<float>{};
  const std::vector<std::uint8_t> gpu_bytes =
      linear ? std::vector<std::uint8_t>{} : renderer.finalImageRgba8();

  const PixelRays rays(scene.camera, kSphereImage, kSphereImage);
  const double radius = kSphereRadiusM;
  std::vector<std::optional<glm::dvec3>> hits(static_cast<std::size_t>(kSphereImage) *
                                              kSphereImage);
  for (int y = 0; y < kSphereImage; ++y) {
    for (int x = 0; x < kSphereImage; ++x) {
      glm::dvec3 origin, direction;
      rays.ray(x, y, &origin, &direction);
      hits[static_cast<std::size_t>(y) * kSphereImage + x] = hitSphere(origin, direction, radius);
    }
  }
  const glm::dvec3 albedo(scene.objects[0].material.base_color_factor);
  double difference2 = 0.0, expected2 = 0.0, worst_bytes = 0.0;
  std::size_t pixels = 0;
  for (int y = 1; y + 1 < kSphereImage; ++y) {
    for (int x = 1; x + 1 < kSphereImage; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * kSphereImage + x;
      if (!hits[i] || !hits[i - 1] || !hits[i + 1] || !hits[i - kSphereImage] ||
          !hits[i + kSphereImage]) {
        continue;
      }
      const glm::dvec3 normal = glm::normalize(*hits[i]);
      glm::dvec3 expected(0.0);
      for (const DirectionalLight& light : scene.lights) expected += formula(normal, albedo, light);
      for (int c = 0; c < 3; ++c) {
        if (linear) {
          const double d = static_cast<double>(gpu_linear[3 * i + c]) - expected[c];
          difference2 += d * d;
          expected2 += expected[c] * expected[c];
        } else {
          const double display = 255.0 * srgbEncode(toneMap(expected[c]));
          worst_bytes = std::max(worst_bytes, std::abs(gpu_bytes[4 * i + c] - display));
        }
      }
      ++pixels;
    }
  }
  detail += ", " + std::to_string(pixels) + " pixels";
  if (!linear) {
    return judged("lambert-sphere", pixels > 0 ? worst_bytes : kNaN, 1.01, Bound::kAtMost,
                  "max |delta|, 8-bit levels",
                  detail + "; 8-bit image: the context has no float colour attachments");
  }
  const double error = expected2 > 0.0 ? std::sqrt(difference2 / expected2) : kNaN;
  return judged("lambert-sphere", error, 0.01, Bound::kBelow, "relative L2", detail);
}

glm::dvec3 skinEdgeStepResponse(double x_mm) {
  return edgeResponse(x_mm);
}

SlabEdgeMeasurement measureSlabShadowEdge(const GlCapabilities& caps,
                                          const RenderSettings& preset) {
  RenderSettings settings = smallSettings(preset, kSlabLightMap);
  settings.light_map_size = kSlabLightMap;
  settings.blur_passes = kSlabBlurPasses;
  settings.poisson_taps = kSlabPoissonTaps;
  settings.shadow_map_size = std::min(settings.shadow_map_size, kSlabMaxShadowMap);
  settings.technique = Technique::kTextureSpace;
  settings.diffuse_only = true;
  settings.cull = false;  // the light map is read whole
  const Scene slab = makeSlabScene();
  Renderer renderer(caps, slab, settings);
  renderer.renderFrame();
  SlabEdgeMeasurement m;
  const int size = renderer.plan().light_map_size;
  m.detail = "builtin:slab, light map " + std::to_string(size) + " " +
             renderer.lightMapFormat().name + ", " + std::to_string(settings.blur_passes) + "x" +
             std::to_string(settings.poisson_taps) + " blur (the suite's edge setup), shadow map " +
             std::to_string(settings.shadow_map_size);
  std::optional<ShadowVisibilityMap> shadow = shadowVisibilityOf(renderer);
  if (size == 0 || !shadow) return m;
  m.shadow = std::make_shared<const ShadowVisibilityMap>(std::move(*shadow));
  lightMapEdgeSamples(renderer.lightMapLinear(), size, slabEdgeGeometry(), &m.x_mm, &m.irradiance);
  return m;
}

CheckResult judgeSlabShadowEdge(const SlabEdgeMeasurement& m, const EdgeStepResponse& response) {
  const std::string unit = "relative 10-90% width, worst of R/G";
  if (!m.shadow || m.x_mm.size() < 4) {
    return judged("slab-shadow-edge", kNaN, 0.10, Bound::kAtMost, unit,
                  m.detail + "; no light map or shadow map");
  }
  const EdgeFit fit = fitEdge(m.x_mm, m.irradiance);
  const glm::dvec3 expected = expectedEdgeWidthMm(*m.shadow, slabEdgeGeometry(), response);
  double error = 0.0;
  for (int c = 0; c < 2; ++c) {
    const double e = std::abs(fit.width_mm[c] / expected[c] - 1.0);
    error = std::isnan(e) || std::isnan(error) ? kNaN : std::max(error, e);
  }
  char widths[96];
  std::snprintf(widths, sizeof widths, "; width R %.3f G %.3f mm, expected %.3f %.3f mm",
                fit.width_mm.r, fit.width_mm.g, expected.r, expected.g);
  return judged("slab-shadow-edge", error, 0.10, Bound::kAtMost, unit, m.detail + widths);
}

CheckResult checkSlabShadowEdge(const GlCapabilities& caps, const RenderSettings& settings,
                                const EdgeStepResponse& response) {
  return judgeSlabShadowEdge(measureSlabShadowEdge(caps, settings), response);
}

Scene selftestHeadScene() {
  DefaultHeadOptions options;
  options.grid = 24;
  options.albedo_size = 128;
  options.kernel_map_size = 64;
  options.hair_fringe = false;
  return makeDefaultHeadScene(options);
}

std::vector<CheckResult> judgeCulledAgainstUnculled(const std::vector<std::uint8_t>& culled,
                                                    const std::vector<std::uint8_t>& unculled,
                                                    const std::string& detail) {
  const ByteDifference d = byteDifference(culled, unculled, 6);
  const double outliers = std::isnan(d.mean) ? kNaN : static_cast<double>(d.above);
  return {judged("culled-vs-unculled-mean", d.mean, 0.1, Bound::kBelow,
                 "mean |delta|, 8-bit levels", detail),
          judged("culled-vs-unculled-outliers", outliers, 20, Bound::kBelow,
                 "channel values off by more than 6 levels", detail)};
}

std::vector<CheckResult> checkCulledAgainstUnculled(const GlCapabilities& caps,
                                                    const RenderSettings& preset) {
  const Scene head = selftestHeadScene();
  RenderSettings settings = headSettings(preset);
  settings.technique = Technique::kTextureSpace;
  // Single-sampled, the bound below. With the board's 4x MSAA the two differ at the silhouette
  // (llvmpipe: about 60 values off by more than 6 levels, mean below 0.02), where the blur misses
  // light from past the cull margin; test_culling_lod bounds that case on its own.
  settings.msaa_samples = 1;
  std::vector<CheckResult> worst;
  for (double orbit : {0.0, 90.0, 180.0}) {
    settings.cull = true;
    Renderer culled(caps, head, settings);
    settings.cull = false;
    Renderer full(caps, head, settings);
    place(culled, 0.6, orbit);
    place(full, 0.6, orbit);
    culled.renderFrame();
    full.renderFrame();
    char detail[160];
    std::snprintf(detail, sizeof detail,
                  "head %s, light map %d, no MSAA, worst of 3 views (this one orbit %g deg)",
                  sizeText(settings.width, settings.height).c_str(), settings.light_map_size,
                  orbit);
    std::vector<CheckResult> view =
        judgeCulledAgainstUnculled(culled.finalImageRgba8(), full.finalImageRgba8(), detail);
    if (worst.empty()) {
      worst = view;
      continue;
    }
    for (std::size_t k = 0; k < view.size(); ++k) {
      if (!(view[k].error <= worst[k].error)) worst[k] = view[k];
    }
  }
  return worst;
}

CheckResult judgeReuse(const std::vector<std::uint8_t>& reused_frame,
                       const std::vector<std::uint8_t>& fresh_frame, bool reused,
                       const std::string& detail) {
  const ByteDifference d = byteDifference(reused_frame, fresh_frame, 0);
  double error = std::isnan(d.mean) ? kNaN : static_cast<double>(d.max);
  std::string why = detail;
  if (!reused) {
    error = kNaN;
    why += "; the frame plan did not reuse the light map";
  }
  return judged("far-lod-reuse", error, 0, Bound::kAtMost, "max |delta|, 8-bit levels", why);
}

CheckResult checkFarReuse(const GlCapabilities& caps, const RenderSettings& preset) {
  const Scene head = selftestHeadScene();
  RenderSettings settings = headSettings(preset);
  settings.technique = Technique::kTextureSpace;
  std::string detail = "head " + sizeText(settings.width, settings.height) + ", light map " +
                       std::to_string(settings.light_map_size);
  // A preset without distance LOD (the defaults lie beyond any camera) gets the suite's far
  // threshold, 4 equivalent metres, so reuse can be exercised at all.
  if (!(settings.lod_far_distance_m < 100.0f)) {
    settings.lod_medium_distance_m = 1.5f;
    settings.lod_far_distance_m = 4.0f;
    detail += ", LOD thresholds of the test suite (the preset has none)";
  }
  const double far_equivalent_m = 1.25 * settings.lod_far_distance_m;
  Renderer reusing(caps, head, settings);
  const double distance_m =
      far_equivalent_m / equivalentDistance(1.0, reusing.headRadius(),
                                            static_cast<double>(reusing.camera().vertical_fov_deg));
  place(reusing, distance_m, 20.0);
  reusing.renderFrame();  // the refresh that starts a far run (unculled, complete)
  const FrameStats second = reusing.renderFrame();
  Renderer fresh(caps, head, settings);
  place(fresh, distance_m, 20.0);
  fresh.renderFrame();
  char text[64];
  std::snprintf(text, sizeof text, ", %.3g equivalent m (far from %.3g)", far_equivalent_m,
                static_cast<double>(settings.lod_far_distance_m));
  return judgeReuse(reusing.finalImageRgba8(), fresh.finalImageRgba8(), second.light_map_reused,
                    detail + text);
}

CheckResult judgeLightMapPaths(const std::vector<std::uint8_t>& selected,
                               const std::vector<std::uint8_t>& other, const std::string& detail) {
  return judged("light-map-path", byteDifference(selected, other, 0).mean, 1.5, Bound::kBelow,
                "mean |delta|, 8-bit levels", detail);
}

CheckResult checkLightMapPath(const GlCapabilities& caps, const RenderSettings& preset) {
  RenderSettings settings = headSettings(preset);
  settings.technique = Technique::kTextureSpace;
  settings.cull = false;
  const Scene head = selftestHeadScene();
  Renderer selected(caps, head, settings);
  const bool selected_half = selected.lightMapFormat().name == std::string(formats::kRgba16f.name);
  const std::string selected_name = selected.lightMapFormat().name;
  if (selected_half || caps.half_float_render_targets) {
    // The other path exists: the same frame through it must give nearly the same image.
    settings.light_map_format =
        selected_half ? LightMapFormatPreference::kRgba8 : LightMapFormatPreference::kRgba16f;
    Renderer other(caps, head, settings);
    selected.renderFrame();
    other.renderFrame();
    return judgeLightMapPaths(selected.finalImageRgba8(), other.finalImageRgba8(),
                              "selected " + selected_name + " against " +
                                  other.lightMapFormat().name + ", head " +
                                  sizeText(settings.width, settings.height) + ", light map " +
                                  std::to_string(settings.light_map_size));
  }
  // RGBA8 only: the slab's lit side, far from the edge and the border, is a blurred constant
  // and must decode to the lit irradiance within one step of the x1/4 encoding.
  const Scene slab = makeSlabScene();
  Renderer renderer(caps, slab, settings);
  renderer.renderFrame();
  const SlabEdgeGeometry geometry = slabEdgeGeometry();
  std::vector<double> x_mm;
  std::vector<glm::dvec3> values;
  lightMapEdgeSamples(renderer.lightMapLinear(), renderer.plan().light_map_size, geometry, &x_mm,
                      &values);
  double worst = values.empty() ? kNaN : 0.0;
  for (std::size_t k = 0; k < x_mm.size(); ++k) {
    const double x = x_mm[k] - geometry.edge_x_mm;
    if (x < 15.0 || x > 0.5 * geometry.size_mm - 10.0) continue;
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(values[k][c] - geometry.lit_irradiance));
    }
  }
  return judged("light-map-path", worst, 4.0 / 255.0, Bound::kAtMost,
                "max |delta|, linear irradiance",
                "selected RGBA8 (the context renders no half float), slab lit side against the "
                "lit irradiance");
}

}  // namespace skin
