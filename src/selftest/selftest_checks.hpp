// The known-answer checks of `skinrender selftest` (issue 17, item 5): each renders a small
// scene for real on the current context and compares it with an answer computed on the CPU, or
// with the same frame rendered another way that must agree. Tolerances are the test suite's
// own (named where each is defined), never looser.
//
// Each check takes its expectation as an argument (the shading formula, the edge response, or
// the frame it must equal, through a pure judge function), so a unit test can hand it a wrong
// one and see it fail; the product passes the real ones.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "config/render_settings.hpp"
#include "gl/capabilities.hpp"
#include "reference/shadow_visibility.hpp"
#include "scene/scene.hpp"
#include "selftest/check_result.hpp"

namespace skin {

// --- Lambert on a sphere (plain technique) against the formula, per pixel ------------------

// Linear diffuse radiance of a surface point with unit normal `normal` and albedo `albedo`
// under `light` (the scene has no ambient): what the plain technique's diffuse must be.
using DiffuseFormula = std::function<glm::dvec3(const glm::dvec3& normal, const glm::dvec3& albedo,
                                                const DirectionalLight& light)>;
// albedo · colour · intensity · max(N·L, 0).
glm::dvec3 lambertDiffuse(const glm::dvec3& normal, const glm::dvec3& albedo,
                          const DirectionalLight& light);

// A 15 mm ball of skin (128 × 256 latitude-longitude grid, 0.37 mm quads), grey, no specular,
// lit from the right and a little above by one unshadowed light, camera 0.1 m away: the
// scene of tests/test_preintegrated_sphere.cpp.
Scene selftestSphereScene();

// `settings` (the preset's) with the plain technique, diffuse only, at 128×128; the image's
// pixels whose centre ray and whose four neighbours' meet the analytic sphere (the rim left
// out: coverage differs there by a pixel) against `formula` at the analytic normal. Error:
// ‖gpu − formula‖₂ / ‖formula‖₂ over those pixels and channels; tolerance 0.01, the bound
// test_preintegrated_sphere puts on plain against the unscattered reference. A context with no
// float colour attachments is read as its 8-bit image instead, against the formula tone-mapped
// and sRGB-encoded: the largest |Δ| within 1.01 levels (test_ambient_light).
CheckResult checkLambertSphere(const GlCapabilities& caps, const RenderSettings& settings,
                               const DiffuseFormula& formula = lambertDiffuse);

// --- The slab's shadow edge against the closed-form edge response --------------------------

// The normalised response of skin to a unit step of light at x = 0, per channel (R, G, B):
// reference/edge_response.hpp's edgeResponse, unfiltered, is the physics.
using EdgeStepResponse = std::function<glm::dvec3(double x_mm)>;
glm::dvec3 skinEdgeStepResponse(double x_mm);

// builtin:slab rendered with `settings` (texture space, diffuse only); its combined light map
// across the edge at texel centres gives a measured 10–90% width per channel. The expected
// width: `response` convolved with the shadow the GPU's lookups see, i.e. its shadow map read
// back and evaluated across the slab by ShadowVisibilityMap::transmittance (the filter the
// reference layer models, whatever its footprint). Error: the larger of red's and green's
// |measured / expected − 1| (blue's 10% and 90% points fall inside the σ = 0.08 mm lobe, far
// below a light-map texel); tolerance 0.10, the bound test_bench_accuracy puts on the slab's
// edge width at light-map resolution. The blur is the one that bound was measured with (1024²,
// 3 passes × 12 taps) whatever the preset, so the check judges the driver, not how closely a
// cheaper preset fits the profile; the rest of `settings` (shadow map up to 2048², format
// preference, dilation) is the preset's.
CheckResult checkSlabShadowEdge(const GlCapabilities& caps, const RenderSettings& settings,
                                const EdgeStepResponse& response = skinEdgeStepResponse);
// The same in its two steps, so one render can be judged against several responses.
struct SlabEdgeMeasurement {
  std::vector<double> x_mm;                           // across the edge, at light-map texel centres
  std::vector<glm::dvec3> irradiance;                 // the combined light map there
  std::shared_ptr<const ShadowVisibilityMap> shadow;  // null: the frame had none
  std::string detail;                                 // what was rendered
};
SlabEdgeMeasurement measureSlabShadowEdge(const GlCapabilities& caps,
                                          const RenderSettings& settings);
CheckResult judgeSlabShadowEdge(const SlabEdgeMeasurement& measurement,
                                const EdgeStepResponse& response = skinEdgeStepResponse);

// --- Frames that must agree -----------------------------------------------------------------

// The scene the frame-equality checks render: the built-in head at CI size (grid 24, 128²
// albedo, 64² kernel map, no hair fringe), as tests/test_culling_lod.cpp does.
Scene selftestHeadScene();

// Culled against unculled: two RGBA8 images of the same frame, culling on and off. The suite's
// bounds (test_culling_lod): mean |Δ| below 0.1 of an 8-bit level, and fewer than 20 channel
// values off by more than 6 levels. One result per bound.
std::vector<CheckResult> judgeCulledAgainstUnculled(const std::vector<std::uint8_t>& culled,
                                                    const std::vector<std::uint8_t>& unculled,
                                                    const std::string& detail);
// The head from the front, the side and the back, with `settings` at 200×120, culled and
// unculled; the worst view of each bound.
std::vector<CheckResult> checkCulledAgainstUnculled(const GlCapabilities& caps,
                                                    const RenderSettings& settings);

// Far-LOD reuse: the frame that reused the previous light map against a fresh renderer's
// frame from the same pose (nothing moved), byte for byte (test_culling_lod reuses the light
// map byte for byte: tolerance 0). `reused` false (the plan did not reuse) fails whatever the
// images say.
CheckResult judgeReuse(const std::vector<std::uint8_t>& reused_frame,
                       const std::vector<std::uint8_t>& fresh_frame, bool reused,
                       const std::string& detail);
CheckResult checkFarReuse(const GlCapabilities& caps, const RenderSettings& settings);

// The light-map format the capabilities select (RGBA16F where renderable, else RGBA8, under
// the preset's preference) against the other path on the same frame: mean |Δ| of the RGBA8
// images below 1.5 levels (test_whole_frame). Where only RGBA8 exists, its light map of the
// slab's lit side (blur of a constant) against the lit irradiance instead, within one 8-bit
// step of its ×¼ encoding (test_irradiance_pass): 4/255.
CheckResult judgeLightMapPaths(const std::vector<std::uint8_t>& selected,
                               const std::vector<std::uint8_t>& other, const std::string& detail);
CheckResult checkLightMapPath(const GlCapabilities& caps, const RenderSettings& settings);

}  // namespace skin
