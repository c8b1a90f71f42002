// The reference's shadow visibility: shadow rays start outside the surface, so a smooth normal
// that faces the light is lit even where its flat triangle does not face it; genuine occluders
// still shadow; and the GPU's own shadow map, evaluated on the CPU as lighting.glsl does, can
// stand in for the rays.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "reference/reference_renderer.hpp"
#include "reference/reference_scene.hpp"
#include "reference/shadow_visibility.hpp"
#include "reference_shadow_scenes.hpp"
#include "reference_test_scenes.hpp"
#include "scene/skin_profile.hpp"

namespace skin {
namespace {

TEST(ReferenceVisibility, CoarseSphereIsUnshadowedWhereItsSmoothNormalFacesTheLight) {
  // A 16x8 lat-long sphere: its flat triangles differ from the smooth normals by up to ~12
  // degrees, so near the terminator many points have smooth N.L > 0 on a triangle that faces
  // away from the light. Nothing but the sphere itself is there: every such point is lit,
  // E = radiance * N.L. (A shadow ray started on the light's side of such a triangle starts
  // inside the sphere and is wrongly shadowed: a faceted band along the terminator.)
  Scene scene;
  SceneObject sphere;
  sphere.mesh = test::makeSphereMesh(0.05f, 8, 16);
  scene.objects = {sphere};
  DirectionalLight light;
  light.direction = glm::normalize(glm::vec3(1.0f, 0.35f, 0.2f));
  light.intensity = 1.5f;
  light.casts_shadow = true;
  scene.lights = {light};
  const ReferenceScene traced(scene);
  const glm::dvec3 l = glm::normalize(glm::dvec3(glm::vec3(light.direction)));
  int checked = 0, on_back_facing_triangles = 0;
  constexpr int kSteps = 16;
  for (std::uint32_t t = 0; t < scene.objects[0].mesh->triangleCount(); ++t) {
    for (int j = 0; j < kSteps; ++j) {
      for (int i = 0; i + j < kSteps; ++i) {
        // Barycentric grid inside the triangle, edges included (at 1e-3 of the way in).
        const double u = 1e-3 + (1.0 - 3e-3) * i / (kSteps - 1);
        const double v = 1e-3 + (1.0 - 3e-3) * j / (kSteps - 1);
        const SurfaceHit hit = traced.surfacePoint(0, t, u, v);
        const glm::dvec3 n = traced.shadingNormal(hit);
        const double n_dot_l = glm::dot(n, l);
        if (!(n_dot_l > 0.0 && n_dot_l <= 0.1)) continue;
        const SurfaceIrradiance e = traced.irradiance(hit, n);
        EXPECT_NEAR(e.irradiance.r, 1.5 * n_dot_l, 1e-12)
            << "triangle " << t << " at (" << u << ", " << v << "), N.L " << n_dot_l
            << ", geometric N.L " << glm::dot(hit.geometric_normal, l);
        EXPECT_EQ(e.visibility[0], 1.0);
        ++checked;
        on_back_facing_triangles += glm::dot(hit.geometric_normal, l) < 0.0;
      }
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(on_back_facing_triangles, 50);  // the case that used to be shadowed
}

TEST(ReferenceVisibility, AClosedBoxBetweenPlaneAndLightStillShadows) {
  // halfShadowedPlaneScene: the slab's straight edge throws its shadow onto x > 0.
  const Scene scene = test::halfShadowedPlaneScene(8, 8);
  const ReferenceScene traced(scene);
  const double n_dot_l = std::sqrt(0.5);
  int lit = 0, shadowed = 0;
  for (double x = -0.03; x <= 0.03; x += 0.0005) {
    if (std::abs(x) < 1e-4) continue;
    for (double y = -0.04; y <= 0.04; y += 0.01) {
      const std::optional<SurfaceHit> hit =
          traced.trace({{x, y, 0.01}, {0, 0, -1}, 0.0, 1.0}, true);
      ASSERT_TRUE(hit.has_value());
      ASSERT_EQ(hit->object, 0u);
      const SurfaceIrradiance e = traced.irradiance(*hit, traced.shadingNormal(*hit));
      EXPECT_NEAR(e.irradiance.g, x < 0.0 ? n_dot_l : 0.0, 1e-12) << x << ", " << y;
      EXPECT_EQ(e.visibility[0], x < 0.0 ? 1.0 : 0.0) << x << ", " << y;
      (x < 0.0 ? lit : shadowed) += 1;
    }
  }
  EXPECT_GT(lit, 400);
  EXPECT_GT(shadowed, 400);
}

// --- the GPU's shadow map on the CPU ---------------------------------------------------------

// A 4x4 depth map read straight through world = shadow coordinates (identity matrix), texel
// centres at 0.125, 0.375, 0.625, 0.875; row 0 at y = 0. Columns 0-1 of rows 0-1 hold an
// occluder at depth 0.25, the rest 0.875 (both exact in float).
ShadowVisibilityMap tinyMap() {
  ShadowVisibilityMap map;
  map.light = 0;
  map.size = 4;
  map.depth = {0.25f,  0.25f,  0.875f, 0.875f,  //
               0.25f,  0.25f,  0.875f, 0.875f,  //
               0.875f, 0.875f, 0.875f, 0.875f,  //
               0.875f, 0.875f, 0.875f, 0.875f};
  return map;
}

TEST(ShadowVisibilityMap, DepthCompareIsBilinearAtTexelCentresAndClampsToTheEdge) {
  const ShadowVisibilityMap map = tinyMap();
  const auto t = [&](double x, double y, double z) { return map.transmittance({x, y, z}); };
  // At a texel centre: that texel alone; the compare is z <= stored (equal is lit).
  EXPECT_EQ(t(0.125, 0.125, 0.25), glm::dvec3(1.0));
  EXPECT_EQ(t(0.125, 0.125, 0.2500001), glm::dvec3(0.0));
  EXPECT_EQ(t(0.875, 0.875, 0.5), glm::dvec3(1.0));
  // x = 0.5625 on row 0: 1.75 texels in, 1/4 of texel 1 (occluded), 3/4 of texel 2 (lit).
  EXPECT_NEAR(t(0.5625, 0.125, 0.5).r, 0.75, 1e-12);
  // (0.5, 0.25): the four texels (1,0), (2,0), (1,1), (2,1) a quarter each, two of them lit.
  EXPECT_NEAR(t(0.5, 0.25, 0.5).g, 0.5, 1e-12);
  // (0.5, 0.5): (1,1) occluded, (2,1), (1,2), (2,2) lit.
  EXPECT_NEAR(t(0.5, 0.5, 0.5).b, 0.75, 1e-12);
  // Below the first texel centre the lookup clamps: at x = 0.02 both taps are column 0, which
  // is occluded (repeating would pull in the lit column 3 with weight 0.42).
  EXPECT_EQ(t(0.02, 0.125, 0.5), glm::dvec3(0.0));
  EXPECT_EQ(t(0.0, 0.0, 0.5), glm::dvec3(0.0));  // the corner itself is inside
  EXPECT_EQ(t(1.0, 1.0, 1.0), glm::dvec3(0.0));  // texel (3,3) at 0.875 < 1
  // Outside [0,1]^3: nothing known to occlude.
  EXPECT_EQ(t(-0.01, 0.125, 0.5), glm::dvec3(1.0));
  EXPECT_EQ(t(0.125, 1.01, 0.5), glm::dvec3(1.0));
  EXPECT_EQ(t(0.125, 0.125, -0.01), glm::dvec3(1.0));
  EXPECT_EQ(t(0.125, 0.125, 1.01), glm::dvec3(1.0));
  // The divide by w: the same map through a matrix that doubles every coordinate and w.
  ShadowVisibilityMap doubled = map;
  doubled.world_to_shadow = glm::dmat4(2.0);
  EXPECT_NEAR(doubled.transmittance({0.5625, 0.125, 0.5}).r, 0.75, 1e-12);
}

TEST(ShadowVisibilityMap, HairOpacityDimsEachChannelAndClampsAtZero) {
  ShadowVisibilityMap map = tinyMap();
  // 2x2 hair map, texel centres at 0.25 and 0.75.
  map.hair_size = 2;
  map.hair_opacity_rgb = {0.2f, 0.4f, 1.2f, 0.0f, 0.0f, 0.0f,  //
                          0.6f, 0.6f, 0.6f, 0.0f, 0.0f, 0.0f};
  const auto t = [&](double x, double y, double z) { return map.transmittance({x, y, z}); };
  // At hair texel (0,0)'s centre; z = 0.2 is lit by every depth texel.
  const glm::dvec3 at_texel = t(0.25, 0.25, 0.2);
  EXPECT_NEAR(at_texel.r, 0.8, 1e-6);
  EXPECT_NEAR(at_texel.g, 0.6, 1e-6);
  EXPECT_EQ(at_texel.b, 0.0);  // 1 - 1.2 clamps to 0
  // (0.5, 0.5): the four hair texels a quarter each: opacity (0.2, 0.25, 0.45).
  const glm::dvec3 mid = t(0.5, 0.5, 0.2);
  EXPECT_NEAR(mid.r, 0.8, 1e-6);
  EXPECT_NEAR(mid.g, 0.75, 1e-6);
  EXPECT_NEAR(mid.b, 0.55, 1e-6);
  // Depth and hair together, at (0.5625, 0.125): depth lets 0.75 through; the hair lookup
  // clamps to row 0 and mixes texels (0,0) and (1,0) at 0.375 : 0.625.
  const glm::dvec3 both = t(0.5625, 0.125, 0.5);
  EXPECT_NEAR(both.r, 0.75 * (1.0 - 0.375 * 0.2), 1e-6);
  EXPECT_NEAR(both.g, 0.75 * (1.0 - 0.375 * 0.4), 1e-6);
  EXPECT_NEAR(both.b, 0.75 * (1.0 - 0.375 * 1.2), 1e-6);
  // Outside the map hair is not looked up either.
  EXPECT_EQ(t(1.5, 0.25, 0.2), glm::dvec3(1.0));
}

// A shadow map of halfShadowedPlaneScene's light built on the CPU the way the GPU's shadow
// pass does: orthographic along the light, each texel the depth of the nearest surface at its
// centre (both faces) plus a slope-scaled polygon offset, 1 where nothing is. The offset, two
// texels times the plane's depth slope at 45 degrees (1), exceeds the plane's depth change
// over the texels a lookup reaches, so the plane does not shadow itself. The edge at x = 0
// projects onto the map's centre line, a texel boundary, so the map's 1-texel PCF ramp is
// centred on the ray-cast edge.
std::shared_ptr<ShadowVisibilityMap> cpuShadowMapOf(const Scene& scene, int size) {
  auto map = std::make_shared<ShadowVisibilityMap>();
  map->light = 0;
  map->size = size;
  const glm::dvec3 l = glm::normalize(glm::dvec3(scene.lights[0].direction));
  const glm::dmat4 view = glm::lookAt(l * 0.2, glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0));
  const glm::dmat4 projection = glm::ortho(-0.08, 0.08, -0.08, 0.08, 0.0, 0.4);
  const glm::dmat4 bias = glm::translate(glm::dmat4(1.0), glm::dvec3(0.5)) *
                          glm::scale(glm::dmat4(1.0), glm::dvec3(0.5));
  map->world_to_shadow = bias * projection * view;
  const glm::dmat4 shadow_to_world = glm::inverse(map->world_to_shadow);
  const ReferenceScene traced(scene);
  const double offset = 2.0 * (0.16 / size) / 0.4;  // in depth units: the range is 0.4 m
  map->depth.resize(static_cast<std::size_t>(size) * size);
  for (int j = 0; j < size; ++j) {
    for (int i = 0; i < size; ++i) {
      const double sx = (i + 0.5) / size, sy = (j + 0.5) / size;
      const glm::dvec4 a = shadow_to_world * glm::dvec4(sx, sy, 0.0, 1.0);
      const glm::dvec4 b = shadow_to_world * glm::dvec4(sx, sy, 1.0, 1.0);
      Ray ray;
      ray.origin = glm::dvec3(a) / a.w;
      ray.direction = glm::dvec3(b) / b.w - ray.origin;
      ray.t_min = 0.0;
      ray.t_max = 1.0;
      const std::optional<SurfaceHit> hit = traced.trace(ray, false);
      map->depth[static_cast<std::size_t>(j) * size + i] =
          hit ? static_cast<float>(hit->t + offset) : 1.0f;  // t runs 0..1 across the depth range
    }
  }
  return map;
}

TEST(ReferenceVisibility, AGpuMapThatMatchesTheRayCastGivesTheRayCastImage) {
  constexpr int kWidth = 120, kHeight = 4;
  const Scene scene = test::halfShadowedPlaneScene(kWidth, kHeight);
  ReferenceOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.sample_spacing_mm = 0.25;
  options.use_cache = false;
  options.diffuse_only = true;
  // 768 texels over 160 mm: 0.21 mm in light space, w = 0.29 mm along x on the plane, so PCF
  // ramps the edge over x in [-w/2, w/2], across rows of surface samples.
  constexpr int kMapSize = 768;
  const double w_mm = 160.0 / kMapSize * std::sqrt(2.0);
  const std::shared_ptr<ShadowVisibilityMap> map = cpuShadowMapOf(scene, kMapSize);
  const double n_dot_l = std::sqrt(0.5);
  for (const bool scatter : {false, true}) {
    options.scatter = scatter;
    options.gpu_visibility = nullptr;
    const ReferenceImage ray_cast = renderReference(scene, options);
    options.gpu_visibility = map;
    const ReferenceImage gpu = renderReference(scene, options);
    EXPECT_NE(gpu.key, ray_cast.key);
    double largest = 0.0;
    int compared = 0;
    for (int row = 0; row < kHeight; ++row) {
      for (int x = 0; x < kWidth; ++x) {
        const double x_mm = test::halfShadowedPlaneXmm(x, kWidth);
        if (std::abs(x_mm) < (scatter ? 1.0 : w_mm)) continue;
        const std::size_t i = static_cast<std::size_t>(row) * kWidth + x;
        ASSERT_EQ(ray_cast.mask[i], 255);
        // Without scatter the images are equal outside the ramp. With it the ramp is scattered
        // too: the ramp is the step blurred by a w-wide box, which the profile turns into
        // (w²/24) · d²/dx² of its step response, to second order (the first cancels: the ramp
        // is centred on the edge). What is left is the surface samples' quantisation of the
        // ramp: measured 6.6e-5 (of the 0.71 step) beyond 1 mm, bounded at 1.4e-4.
        const double h = 0.01;
        const glm::dvec3 second =
            (skinProfileStepResponse(x_mm + h) - 2.0 * skinProfileStepResponse(x_mm) +
             skinProfileStepResponse(x_mm - h)) /
            (h * h);
        for (int c = 0; c < 3; ++c) {
          const double predicted = scatter ? n_dot_l * w_mm * w_mm / 24.0 * second[c] : 0.0;
          const double d = gpu.linear_rgb[3 * i + c] - ray_cast.linear_rgb[3 * i + c] - predicted;
          largest = std::max(largest, std::abs(d));
          EXPECT_NEAR(d, 0.0, scatter ? 1.4e-4 : 1e-6)
              << (scatter ? "scatter" : "no scatter") << ", x " << x_mm << " mm, channel " << c;
        }
        ++compared;
      }
    }
    EXPECT_GT(compared, 400);
    std::printf("%s: largest |gpu map - ray cast - predicted| %.3g beyond the edge\n",
                scatter ? "scatter" : "no scatter", largest);
  }
}

TEST(ReferenceVisibility, WithAGpuMapOtherLightsAreUnshadowed) {
  // Two shadow-casting lights; the map (which lights everything) stands for light 1. Light 0,
  // shadowed by the slab on x > 0 when ray cast, is unshadowed: the GPU shadows one caster.
  Scene scene = test::halfShadowedPlaneScene(8, 8);
  DirectionalLight overhead;
  overhead.direction = {0.0f, 0.0f, 1.0f};
  overhead.intensity = 0.5f;
  overhead.casts_shadow = true;
  scene.lights.push_back(overhead);
  auto map = std::make_shared<ShadowVisibilityMap>();
  map->light = 1;
  map->size = 1;
  map->depth = {1.0f};
  const ReferenceScene ray_cast(scene);
  const ReferenceScene gpu(scene, map);
  const std::optional<SurfaceHit> hit = gpu.trace({{0.01, 0.0, 0.01}, {0, 0, -1}, 0.0, 1.0}, true);
  ASSERT_TRUE(hit.has_value());
  const glm::dvec3 n(0.0, 0.0, 1.0);
  EXPECT_NEAR(ray_cast.irradiance(*hit, n).irradiance.r, 0.5, 1e-12);  // light 0 shadowed
  const SurfaceIrradiance e = gpu.irradiance(*hit, n);
  EXPECT_NEAR(e.irradiance.r, std::sqrt(0.5) + 0.5, 1e-12);
  EXPECT_EQ(e.visibility[0], 1.0);
  EXPECT_EQ(e.visibility[1], 1.0);
  // The map's light index must be one of the scene's lights, its sizes consistent.
  ReferenceOptions options;
  options.width = options.height = 8;
  options.use_cache = false;
  map->light = 2;
  options.gpu_visibility = map;
  EXPECT_THROW(renderReference(scene, options), std::invalid_argument);
  map->light = 1;
  map->depth.push_back(1.0f);
  EXPECT_THROW(renderReference(scene, options), std::invalid_argument);
}

}  // namespace
}  // namespace skin
