// `builtin:slab` (scene/slab_scene.hpp): the mesh is what the texture-space passes need, the
// shadow edge lies where slabEdgeGeometry says, and the CPU reference reproduces the closed-form
// edge response E(x) there (reference/edge_response.hpp).
#include "scene/slab_scene.hpp"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

#include "reference/edge_response.hpp"
#include "reference/reference_renderer.hpp"
#include "reference/reference_scene.hpp"
#include "scene/input_error.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(SlabScene, SkinIsAFlatRegularGridWithAnInsetChart) {
  const SlabSceneOptions options;
  const Scene scene = makeSlabScene(options);
  ASSERT_EQ(scene.objects.size(), 2u);
  const SceneObject& slab = scene.objects[0];
  EXPECT_EQ(slab.role, MeshRole::kSkin);
  const Mesh& mesh = slab.mesh;
  const auto n = static_cast<std::size_t>(options.grid);
  EXPECT_GE(n, 64u);
  ASSERT_EQ(mesh.vertexCount(), (n + 1) * (n + 1));
  EXPECT_EQ(mesh.triangleCount(), 2 * n * n);
  ASSERT_EQ(mesh.normals.size(), mesh.vertexCount());
  ASSERT_EQ(mesh.tangents.size(), mesh.vertexCount());
  ASSERT_EQ(mesh.uv0.size(), mesh.vertexCount());
  EXPECT_TRUE(mesh.uv1.empty());
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    lo = glm::min(lo, mesh.positions[i]);
    hi = glm::max(hi, mesh.positions[i]);
    EXPECT_EQ(mesh.normals[i], glm::vec3(0.0f, 0.0f, 1.0f));
    EXPECT_EQ(mesh.tangents[i], glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    for (int k = 0; k < 2; ++k) {
      EXPECT_GE(mesh.uv0[i][k], 1.0f / 32.0f - 1e-6f);
      EXPECT_LE(mesh.uv0[i][k], 31.0f / 32.0f + 1e-6f);
    }
  }
  EXPECT_GE(hi.x - lo.x, 0.1f);
  EXPECT_FLOAT_EQ(hi.x - lo.x, static_cast<float>(options.size_mm * 1e-3));
  EXPECT_FLOAT_EQ(hi.y - lo.y, static_cast<float>(options.size_mm * 1e-3));
  EXPECT_EQ(lo.z, 0.0f);
  EXPECT_EQ(hi.z, 0.0f);
  // Every triangle faces +Z (counter-clockwise seen from the camera and the light) and has the
  // same area: a regular grid.
  const double quad_m = options.size_mm * 1e-3 / options.grid;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const glm::dvec3 a(mesh.positions[mesh.indices[3 * t]]);
    const glm::dvec3 b(mesh.positions[mesh.indices[3 * t + 1]]);
    const glm::dvec3 c(mesh.positions[mesh.indices[3 * t + 2]]);
    const glm::dvec3 cross = glm::cross(b - a, c - a);
    EXPECT_GT(cross.z, 0.0);
    EXPECT_NEAR(0.5 * cross.z, 0.5 * quad_m * quad_m, 1e-5 * quad_m * quad_m);  // float corners
  }
  // Neutral skin: grey, no textures, no kernel-size map.
  const Material& m = slab.material;
  EXPECT_EQ(m.base_color_factor, glm::vec4(0.8f, 0.8f, 0.8f, 1.0f));
  EXPECT_FALSE(m.base_color || m.normal_map || m.specular_map || m.kernel_size_map ||
               m.occlusion_map);
  // One shadow-casting light, no ambient.
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_TRUE(scene.lights[0].casts_shadow);
  EXPECT_TRUE(scene.ambient.isZero());
}

// Sorted corners of a triangle edge, to match the two triangles that share it.
using EdgeKey = std::tuple<float, float, float, float, float, float>;
EdgeKey edgeKey(const glm::vec3& a, const glm::vec3& b) {
  const bool swap = std::tie(a.x, a.y, a.z) > std::tie(b.x, b.y, b.z);
  const glm::vec3& p = swap ? b : a;
  const glm::vec3& q = swap ? a : b;
  return {p.x, p.y, p.z, q.x, q.y, q.z};
}

TEST(SlabScene, OccluderIsAClosedBoxOutsideTheCameraView) {
  const Scene scene = makeSlabScene();
  const SceneObject& box = scene.objects[1];
  EXPECT_EQ(box.role, MeshRole::kOpaque);
  // Closed: every edge is shared by exactly two triangles, which run it in opposite directions.
  std::map<EdgeKey, int> uses;  // +1 one way, +100 the other
  const Mesh& mesh = box.mesh;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    for (int e = 0; e < 3; ++e) {
      const glm::vec3& a = mesh.positions[mesh.indices[3 * t + e]];
      const glm::vec3& b = mesh.positions[mesh.indices[3 * t + (e + 1) % 3]];
      uses[edgeKey(a, b)] += std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z) ? 1 : 100;
    }
  }
  for (const auto& [key, count] : uses) EXPECT_EQ(count, 101);
  // Outward: each face's normal points away from the box's centre.
  glm::dvec3 centre(0.0);
  for (const glm::vec3& p : mesh.positions) centre += glm::dvec3(p);
  centre /= static_cast<double>(mesh.positions.size());
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const glm::dvec3 a(mesh.positions[mesh.indices[3 * t]]);
    const glm::dvec3 b(mesh.positions[mesh.indices[3 * t + 1]]);
    const glm::dvec3 c(mesh.positions[mesh.indices[3 * t + 2]]);
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0 - centre), 0.0);
  }
  // Out of view at 800x480 and at 3:1, inside the near and far planes' range of depths.
  const Camera& cam = scene.camera;
  for (double aspect : {800.0 / 480.0, 3.0}) {
    const glm::dmat4 clip =
        glm::perspective(glm::radians(static_cast<double>(cam.vertical_fov_deg)), aspect,
                         static_cast<double>(cam.near_m), static_cast<double>(cam.far_m)) *
        glm::lookAt(glm::dvec3(cam.position), glm::dvec3(cam.target), glm::dvec3(cam.up));
    for (const glm::vec3& p : mesh.positions) {
      const glm::dvec4 q = clip * glm::dvec4(glm::dvec3(p), 1.0);
      EXPECT_GT(std::abs(q.x / q.w), 1.0) << "aspect " << aspect;
    }
    // The slab's corners are outside the view too: the slab fills it.
    for (const glm::vec3& p :
         {scene.objects[0].mesh->positions.front(), scene.objects[0].mesh->positions.back()}) {
      const glm::dvec4 q = clip * glm::dvec4(glm::dvec3(p), 1.0);
      EXPECT_GT(std::abs(q.x / q.w), 1.0);
      EXPECT_GT(std::abs(q.y / q.w), 1.0);
    }
  }
  // A pixel covers at most 0.1 mm of the slab at 800x480.
  const double half_height_mm =
      std::tan(glm::radians(static_cast<double>(cam.vertical_fov_deg)) / 2.0) * cam.position.z *
      1e3;
  EXPECT_LE(2.0 * half_height_mm / 480.0, 0.1);
  EXPECT_GE(half_height_mm * 800.0 / 480.0, 29.9);  // ±30 mm across the edge
  EXPECT_LT(cam.near_m, cam.position.z - 0.06f);    // the box's top is 52 mm above the slab
  EXPECT_GT(cam.far_m, cam.position.z);
}

TEST(SlabScene, LoadSceneOrDefaultResolvesBuiltinNames) {
  const Scene slab = loadSceneOrDefault("builtin:slab", "");
  EXPECT_EQ(slab.name, "slab");
  ASSERT_EQ(slab.objects.size(), 2u);
  EXPECT_EQ(slab.objects[0].mesh->positions, makeSlabScene().objects[0].mesh->positions);
  try {
    loadSceneOrDefault("builtin:nope", "");
    FAIL() << "builtin:nope was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("builtin:nope"), std::string::npos) << message;
    EXPECT_NE(message.find("builtin:head"), std::string::npos) << message;
    EXPECT_NE(message.find("builtin:slab"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_THROW(loadSceneOrDefault("builtin:slab", "roles.skin.json"), InputError);
  EXPECT_THROW(loadSceneOrDefault("builtin:", ""), InputError);
}

TEST(SlabScene, LoadSceneOrDefaultBuiltinHeadIsTheDefaultHead) {
  const Scene head = loadSceneOrDefault("builtin:head", "");
  const Scene empty = loadSceneOrDefault("", "");
  EXPECT_EQ(head.name, empty.name);
  ASSERT_EQ(head.objects.size(), empty.objects.size());
  EXPECT_EQ(head.objects[0].mesh->positions, empty.objects[0].mesh->positions);
}

TEST(SlabScene, RayCastShadowEdgeIsWhereTheGeometrySays) {
  const SlabSceneOptions options;
  const Scene scene = makeSlabScene(options);
  const SlabEdgeGeometry geometry = slabEdgeGeometry(options);
  EXPECT_NEAR(geometry.edge_x_mm, 0.0, 1e-4);  // through the slab's centre
  EXPECT_NEAR(geometry.lit_irradiance, 1.0, 1e-6);
  const ReferenceScene traced(scene);
  const glm::dvec3 up(0.0, 0.0, 1.0);
  const glm::dvec3 down(0.0, 0.0, -1.0);  // not −up: −0 components miss BVH nodes at y = 0
  // Straight along the whole slab: 1 mm and 0.01 mm either side, from y = −55 to +55 mm.
  for (double y_mm = -55.0; y_mm <= 55.0; y_mm += 5.0) {
    for (double offset_mm : {-1.0, -0.01, 0.01, 1.0}) {
      const glm::dvec3 point = geometry.centre_m +
                               (geometry.edge_x_mm + offset_mm) * 1e-3 * geometry.across +
                               y_mm * 1e-3 * geometry.along;
      EXPECT_NEAR(slabAcrossEdgeMm(geometry, point), offset_mm, 1e-9);
      const std::optional<SurfaceHit> hit = traced.trace({point + 0.01 * up, down, 0.0, 1.0}, true);
      ASSERT_TRUE(hit.has_value());
      ASSERT_EQ(hit->object, 0u);
      // The uv0 mapping agrees with the world one at the hit.
      EXPECT_NEAR(slabAcrossEdgeMmFromUv(geometry, traced.uv0(*hit)), offset_mm, 1e-4);
      const SurfaceIrradiance e = traced.irradiance(*hit, traced.shadingNormal(*hit));
      const double expected = offset_mm > 0.0 ? geometry.lit_irradiance : 0.0;
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(e.irradiance[c], expected, 1e-6)
            << "x " << offset_mm << " mm, y " << y_mm << " mm";
      }
    }
  }
  // Far into the dark half and to the lit border.
  for (double x_mm : {-59.0, -30.0, 30.0, 59.0}) {
    const glm::dvec3 point = geometry.centre_m + x_mm * 1e-3 * geometry.across;
    const std::optional<SurfaceHit> hit = traced.trace({point + 0.01 * up, down, 0.0, 1.0}, true);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(traced.irradiance(*hit, traced.shadingNormal(*hit)).irradiance.g,
                x_mm > 0.0 ? 1.0 : 0.0, 1e-6);
  }
}

// The reference rendered on a strip of pixels across the edge: the camera's field of view cut
// down so `height` rows still see ±30 mm across the edge over `width` columns.
struct EdgeRow {
  std::vector<double> x_mm;
  std::vector<glm::dvec3> irradiance;  // linear colour / albedo
  double seconds = 0.0;
};
EdgeRow referenceEdgeRow(const ReferenceOptions& base, int width, int height) {
  SlabSceneOptions slab_options;
  slab_options.specular_intensity = 0.0f;  // diffuse only: the pixel is albedo · M
  Scene scene = makeSlabScene(slab_options);
  const SlabEdgeGeometry geometry = slabEdgeGeometry(slab_options);
  const double distance_m = scene.camera.position.z;
  const double half_width_m = 0.030;
  const double half_height_m = half_width_m * height / width;
  scene.camera.vertical_fov_deg =
      static_cast<float>(2.0 * std::atan(half_height_m / distance_m) * 180.0 / kPi);
  ReferenceOptions options = base;
  options.width = width;
  options.height = height;
  options.use_cache = false;
  const ReferenceImage image = renderReference(scene, options);
  // The pixel centre's ray meets the slab at ndc_x · aspect · tan(fov / 2) · distance.
  const double tan_half =
      std::tan(glm::radians(static_cast<double>(scene.camera.vertical_fov_deg)) / 2.0);
  const double aspect = static_cast<double>(width) / height;
  const double albedo = static_cast<double>(scene.objects[0].material.base_color_factor.r);
  EdgeRow row;
  row.seconds = image.compute_seconds;
  const int y = height / 2;
  for (int x = 0; x < width; ++x) {
    const double ndc_x = (x + 0.5) / width * 2.0 - 1.0;
    const glm::dvec3 world(ndc_x * aspect * tan_half * distance_m, 0.0, 0.0);
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
    row.x_mm.push_back(slabAcrossEdgeMm(geometry, world));
    row.irradiance.push_back(
        glm::dvec3(image.linear_rgb[i], image.linear_rgb[i + 1], image.linear_rgb[i + 2]) / albedo);
  }
  return row;
}

// The reference's diffusion on the slab against E(x), unfiltered: its shadows are exact, and
// its only departures from the model are the core (the narrowest Gaussian as a delta, inside
// ±0.25 mm by construction), the surface samples' quadrature of the Gaussians and the gather's
// cutoff. Measured on this strip (640x2, 0.094 mm pixels), largest deviation outside the core
// in % of the step, R/G/B, each at the first pixels past ±0.25 mm (|x − x₀| = 0.33 mm):
//   spacing 0.30 mm, cutoff 3σ (the defaults): 0.33 / 0.76 / 0.62
//   spacing 0.30 mm, cutoff 4σ:                0.24 / 0.62 / 0.53   (6σ: the same)
//   spacing 0.15 mm, cutoff 3σ:                0.18 / 0.36 / 0.28
//   spacing 0.15 mm, cutoff 4σ:                0.07 / 0.19 / 0.15
//   spacing 0.10 mm, cutoff 4σ:                0.03 / 0.07 / 0.05
//   spacing 0.05 mm, cutoff 4σ:                0.01 / 0.02 / 0.03
// The spacing bounds it (about as its square): on this grid (1.875 mm quads) the nominal
// 0.3 mm puts samples 0.375 mm apart along x, coarser than σ = 0.22 mm of the second Gaussian
// (green's 0.336, blue's 0.344), whose half-plane sum then misses the integral next to the
// edge. The 3σ cutoff adds ~0.1% (a truncated Gaussian, renormalised, steps less steeply than
// Φ); 4σ has converged. So the test runs at 0.15 mm and 4σ (0.6 s).
TEST(SlabScene, CpuReferenceMatchesTheClosedFormEdgeResponse) {
  ReferenceOptions options;
  options.sample_spacing_mm = 0.15;
  options.cutoff_sigmas = 4.0;
  const EdgeRow row = referenceEdgeRow(options, 640, 2);
  const EdgeFit fit = fitEdge(row.x_mm, row.irradiance);
  std::printf(
      "reference %.2f s: x0 %.5f mm, dark %.5f %.5f %.5f, lit %.5f %.5f %.5f, max deviation "
      "%.3f %.3f %.3f %% at %.3f %.3f %.3f mm, 10-90%% width %.4f %.4f %.4f mm (E: %.4f %.4f "
      "%.4f)\n",
      row.seconds, fit.edge_mm, fit.dark.r, fit.dark.g, fit.dark.b, fit.lit.r, fit.lit.g, fit.lit.b,
      fit.max_deviation_percent.r, fit.max_deviation_percent.g, fit.max_deviation_percent.b,
      fit.max_deviation_at_mm.r, fit.max_deviation_at_mm.g, fit.max_deviation_at_mm.b,
      fit.width_mm.r, fit.width_mm.g, fit.width_mm.b, fit.model_width_mm.r, fit.model_width_mm.g,
      fit.model_width_mm.b);
  EXPECT_NEAR(fit.edge_mm, 0.0, 0.005);  // where slabEdgeGeometry puts it
  EXPECT_GE(fit.samples_outside_core, 630u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LE(fit.max_deviation_percent[c], 0.5) << "channel " << c;
    // In units of the lit irradiance: dark is 0, lit is 1 (no ambient, nothing else lit).
    EXPECT_NEAR(fit.dark[c], 0.0, 1e-3) << "channel " << c;
    EXPECT_NEAR(fit.lit[c], 1.0, 1e-3) << "channel " << c;
  }
  // Widths: red's and green's 10% and 90% points lie outside the core, so the delta does not
  // move them; linear interpolation between 0.094 mm pixels does, by up to ~1% for green. Blue's
  // lie inside it (its delta carries 0.649 of the step), so its width is the delta's, not E's.
  EXPECT_NEAR(fit.width_mm.r, fit.model_width_mm.r, 0.01 * fit.model_width_mm.r);
  EXPECT_NEAR(fit.width_mm.g, fit.model_width_mm.g, 0.02 * fit.model_width_mm.g);
}

}  // namespace
}  // namespace skin
