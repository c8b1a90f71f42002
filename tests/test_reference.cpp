// The CPU reference renderer: ray-cast shadows land where geometry says, the final pass's
// specular and tone map are reproduced exactly, the camera matches the GPU's, the kernel-size
// map scales the profile as the GPU's blur does, and the cache returns what was computed under
// a key that covers everything the image depends on.
#include <gtest/gtest.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>

#include "reference/reference_renderer.hpp"
#include "reference/reference_scene.hpp"
#include "reference_shadow_scenes.hpp"
#include "reference_test_scenes.hpp"
#include "scene/default_head.hpp"
#include "scene/skin_profile.hpp"

namespace skin {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A fresh, empty cache directory per test.
std::string tempCacheDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("skin-reference-test-" + name + "-" +
                    std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

TEST(ReferenceScene, ShadowOfASmallOccluderMatchesItsProjectedFootprint) {
  // A closed 10 x 10 x 2 mm box 20 mm above a plane, light at 45° towards +x: the shadow is the
  // union of its bottom (moved 20 mm towards -x) and top (22 mm) faces' projections.
  Scene scene;
  SceneObject ground;
  ground.mesh = test::makePlaneMesh(0.1f, 10);
  SceneObject occluder;
  occluder.mesh = test::makeBoxMesh({-0.005f, -0.005f, 0.02f}, {0.005f, 0.005f, 0.022f});
  occluder.role = MeshRole::kOpaque;
  scene.objects = {ground, occluder};
  DirectionalLight light;
  light.direction = glm::normalize(glm::vec3(1.0f, 0.0f, 1.0f));
  light.intensity = 2.0f;
  light.casts_shadow = true;
  scene.lights = {light};
  const ReferenceScene traced(scene);
  const double lit = 2.0 * std::sqrt(0.5);
  int shadowed = 0;
  for (double y = -0.012; y <= 0.012; y += 0.001) {
    for (double x = -0.035; x <= 0.01; x += 0.001) {
      // Inside the footprint [-27, -15] x [-5, 5] mm, outside, or too near its edge to say.
      const double dx = std::max(std::abs(x + 0.021) - 0.006, 0.0);
      const double dy = std::max(std::abs(y) - 0.005, 0.0);
      const bool inside = std::abs(x + 0.021) < 0.006 && std::abs(y) < 0.005;
      const double edge =
          inside ? std::min(0.006 - std::abs(x + 0.021), 0.005 - std::abs(y)) : std::hypot(dx, dy);
      if (edge < 2e-4) continue;
      const std::optional<SurfaceHit> hit =
          traced.trace({{x, y, 0.001}, {0.0, 0.0, -1.0}, 0.0, 1.0}, true);
      ASSERT_TRUE(hit.has_value());
      ASSERT_EQ(hit->object, 0u);
      const SurfaceIrradiance e = traced.irradiance(*hit, traced.shadingNormal(*hit));
      EXPECT_NEAR(e.irradiance.r, inside ? 0.0 : lit, 1e-12) << x << ", " << y;
      EXPECT_EQ(e.visibility[0], inside ? 0.0 : 1.0);
      shadowed += inside;
    }
  }
  EXPECT_GT(shadowed, 50);
}

TEST(ReferenceScene, HairTransmitsOneMinusItsColouredOpacityPerLayer) {
  // Two stacked hair cards over a lit plane, light straight down: behind one card the plane
  // keeps 1 - a (1 - c) of its light per channel, behind both the product; opaque geometry
  // still blocks. Hair is not an opaque hit for primary rays.
  Scene scene;
  SceneObject ground;
  ground.mesh = test::makePlaneMesh(0.1f, 10);
  SceneObject card;
  card.mesh = test::makePlaneMesh(0.02f, 1, 0.01f, -0.01f);  // x in [-20, 0] mm
  card.role = MeshRole::kHair;
  card.material.base_color_factor = glm::vec4(0.6f, 0.4f, 0.2f, 0.5f);
  SceneObject upper = card;
  upper.mesh = test::makePlaneMesh(0.01f, 1, 0.02f, -0.015f);  // x in [-20, -10] mm
  scene.objects = {ground, card, upper};
  DirectionalLight light;
  light.direction = {0.0f, 0.0f, 1.0f};
  light.casts_shadow = true;
  scene.lights = {light};
  const ReferenceScene traced(scene);
  auto irradianceAt = [&](double x) {
    const std::optional<SurfaceHit> hit =
        traced.trace({{x, 0.0, 0.05}, {0, 0, -1}, 0.0, 1.0}, true);
    EXPECT_TRUE(hit.has_value());
    EXPECT_EQ(hit->object, 0u) << "hair is not an opaque hit";
    return traced.irradiance(*hit, traced.shadingNormal(*hit));
  };
  const glm::dvec3 one = glm::dvec3(1.0) - 0.5 * (glm::dvec3(1.0) - glm::dvec3(0.6, 0.4, 0.2));
  const SurfaceIrradiance open = irradianceAt(0.01);
  const SurfaceIrradiance single = irradianceAt(-0.005);
  const SurfaceIrradiance both = irradianceAt(-0.015);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(open.irradiance[c], 1.0, 1e-12);
    EXPECT_NEAR(single.irradiance[c], one[c], 1e-6) << c;
    EXPECT_NEAR(both.irradiance[c], one[c] * one[c], 1e-6) << c;
  }
  EXPECT_NEAR(single.visibility[0], (one.r + one.g + one.b) / 3.0, 1e-6);
  // The layers a camera ray crosses, front to back.
  const auto layers = traced.hairLayers({{-0.015, 0.0, 0.05}, {0, 0, -1}, 0.0, 1.0});
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_EQ(layers[0].hit.object, 2u);
  EXPECT_EQ(layers[1].hit.object, 1u);
  EXPECT_NEAR(layers[0].color.a, 0.5, 1e-6);

  // In the image, skin seen through hair is not skin to measure: the mask leaves it out.
  scene.objects[0].role = MeshRole::kSkin;
  scene.camera.position = {0.0f, 0.0f, 0.15f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.up = {0.0f, 1.0f, 0.0f};
  scene.camera.vertical_fov_deg = 20.0f;
  ReferenceOptions options;
  options.width = options.height = 32;
  options.use_cache = false;
  options.sample_spacing_mm = 2.0;
  const ReferenceImage image = renderReference(scene, options);
  // Columns left of centre look through the card (x < 0), right of centre at open skin.
  EXPECT_EQ(image.mask[16 * 32 + 10], 0);
  EXPECT_EQ(image.mask[16 * 32 + 24], 255);
}

// The final pass's formulas, written out again from shaders_es/final.frag.
double expectedSpecular(const glm::dvec3& n, const glm::dvec3& l, const glm::dvec3& v, double m,
                        double rho_s) {
  const double nl = glm::dot(n, l);
  if (nl <= 0.0) return 0.0;
  const glm::dvec3 h = l + v;
  const double nh = glm::dot(n, glm::normalize(h));
  const double beckmann =
      std::exp((nh * nh - 1.0) / (nh * nh * m * m)) / (kPi * m * m * std::pow(nh, 4.0));
  const double schlick =
      0.028 + 0.972 * std::pow(1.0 - std::max(glm::dot(v, glm::normalize(h)), 0.0), 5.0);
  return nl * rho_s * beckmann * schlick / glm::dot(h, h);
}
double expectedDisplay(double linear) {
  const double t = linear <= 0.8 ? linear : 0.8 + 0.2 * (1.0 - std::exp(-(linear - 0.8) / 0.2));
  const double c = std::min(std::max(t, 0.0), 1.0);
  return c < 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

Scene litPlaneScene() {
  Scene scene;
  SceneObject plane;
  plane.mesh = test::makePlaneMesh(0.08f, 8);
  plane.material.base_color_factor = glm::vec4(0.5f, 0.4f, 0.3f, 1.0f);
  plane.material.roughness = 0.3f;
  plane.material.specular_intensity = 0.8f;
  scene.objects = {plane};
  DirectionalLight light;
  light.direction = glm::normalize(glm::vec3(0.2f, 0.5f, 1.0f));
  light.color = glm::vec3(1.0f, 0.9f, 0.8f);
  light.intensity = 1.2f;
  scene.lights = {light};
  scene.camera.position = {0.0f, -0.05f, 0.12f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.vertical_fov_deg = 40.0f;
  return scene;
}

TEST(ReferenceRenderer, LitPlaneMatchesTheFinalPassFormulasPerPixel) {
  // On a flat plane the normal is exact and a constant irradiance diffuses to itself, so every
  // pixel is albedo · E + radiance · specular, which this test computes independently: the
  // pixel's ray from the camera's basis and tan(fov / 2), intersected with z = 0 analytically.
  const Scene scene = litPlaneScene();
  ReferenceOptions options;
  options.width = 48;
  options.height = 32;
  options.sample_spacing_mm = 1.0;
  options.use_cache = false;
  const ReferenceImage image = renderReference(scene, options);
  ASSERT_EQ(image.linear_rgb.size(), 48u * 32u * 3u);

  const glm::dvec3 eye(scene.camera.position);
  const glm::dvec3 forward = glm::normalize(glm::dvec3(scene.camera.target) - eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(scene.camera.up)));
  const glm::dvec3 up = glm::cross(right, forward);
  const double tan_half = std::tan(20.0 * kPi / 180.0);
  const double aspect = 48.0 / 32.0;
  const glm::dvec3 l = glm::normalize(glm::dvec3(0.2, 0.5, 1.0));
  const glm::dvec3 radiance = glm::dvec3(1.0, 0.9, 0.8) * 1.2;
  const glm::dvec3 albedo(0.5, 0.4, 0.3);
  const glm::dvec3 n(0.0, 0.0, 1.0);
  int on_plane = 0, off_plane = 0;
  for (int row = 0; row < 32; ++row) {
    for (int x = 0; x < 48; ++x) {
      const double sx = ((x + 0.5) / 48 * 2 - 1) * tan_half * aspect;
      const double sy = (1 - (row + 0.5) / 32 * 2) * tan_half;
      const glm::dvec3 dir = forward + sx * right + sy * up;
      const double t = -eye.z / dir.z;
      const glm::dvec3 p = eye + t * dir;
      const std::size_t i = static_cast<std::size_t>(row) * 48 + x;
      glm::dvec3 expected(0.02, 0.02, 0.025);
      const bool inside = std::abs(p.x) < 0.04 && std::abs(p.y) < 0.04;
      if (std::abs(std::abs(p.x) - 0.04) < 1e-4 || std::abs(std::abs(p.y) - 0.04) < 1e-4) continue;
      if (inside) {
        const glm::dvec3 v = glm::normalize(eye - p);
        expected =
            albedo * radiance * glm::dot(n, l) + radiance * expectedSpecular(n, l, v, 0.3, 0.8);
        ++on_plane;
        EXPECT_EQ(image.mask[i], 255);
      } else {
        ++off_plane;
        EXPECT_EQ(image.mask[i], 0);
      }
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(image.linear_rgb[3 * i + c], expected[c], 1e-5 * (1 + expected[c]))
            << "pixel " << x << ", " << row << " channel " << c;
        const double display =
            inside ? expectedDisplay(expected[c])
                   : (expected[c] < 0.0031308 ? 12.92 * expected[c]
                                              : 1.055 * std::pow(expected[c], 1 / 2.4) - 0.055);
        EXPECT_NEAR(image.srgb_rgba[4 * i + c], display * 255.0, 0.5 + 1e-6);
      }
      EXPECT_EQ(image.srgb_rgba[4 * i + 3], 255);
    }
  }
  EXPECT_GT(on_plane, 300);
  EXPECT_GT(off_plane, 50);
}

TEST(ReferenceRenderer, LitSphereSpecularMatchesTheFormula) {
  // A black, glossy sphere: the image is specular only. The mesh's interpolated normals differ
  // from the analytic sphere's by ~1e-3 at 128 segments, hence the percent tolerance.
  Scene scene;
  SceneObject sphere;
  sphere.mesh = test::makeSphereMesh(0.05f, 96, 192);
  sphere.material.base_color_factor = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  sphere.material.roughness = 0.4f;
  sphere.material.specular_intensity = 1.0f;
  scene.objects = {sphere};
  DirectionalLight light;
  light.direction = glm::normalize(glm::vec3(-0.3f, 0.4f, 1.0f));
  light.casts_shadow = true;
  scene.lights = {light};
  scene.camera.position = {0.0f, 0.0f, 0.3f};
  scene.camera.vertical_fov_deg = 25.0f;
  ReferenceOptions options;
  options.width = 40;
  options.height = 40;
  options.sample_spacing_mm = 2.0;
  options.use_cache = false;
  const ReferenceImage image = renderReference(scene, options);
  const glm::dvec3 eye(0.0, 0.0, 0.3);
  const glm::dvec3 l = glm::normalize(glm::dvec3(-0.3, 0.4, 1.0));
  const double tan_half = std::tan(12.5 * kPi / 180.0);
  int checked = 0;
  for (int row = 0; row < 40; ++row) {
    for (int x = 0; x < 40; ++x) {
      const glm::dvec3 dir = glm::normalize(glm::dvec3(((x + 0.5) / 40 * 2 - 1) * tan_half,
                                                       (1 - (row + 0.5) / 40 * 2) * tan_half, -1));
      // |eye + t dir| = r
      const double b = glm::dot(eye, dir);
      const double disc = b * b - (glm::dot(eye, eye) - 0.05 * 0.05);
      if (disc < 1e-4 * 0.05 * 0.05) continue;  // miss, or too near the silhouette
      const double t = -b - std::sqrt(disc);
      const glm::dvec3 p = eye + t * dir;
      const glm::dvec3 n = glm::normalize(p);
      const glm::dvec3 v = -dir;
      const double expected = expectedSpecular(n, l, v, 0.4, 1.0);
      const std::size_t i = static_cast<std::size_t>(row) * 40 + x;
      EXPECT_NEAR(image.linear_rgb[3 * i], expected, 0.02 * expected + 2e-4)
          << "pixel " << x << ", " << row;
      ++checked;
    }
  }
  EXPECT_GT(checked, 400);
}

TEST(ReferenceRenderer, BackFacesAreCulledAndTheFarPlaneClips) {
  Scene scene = litPlaneScene();
  ReferenceOptions options;
  options.width = 16;
  options.height = 16;
  options.sample_spacing_mm = 2.0;
  options.use_cache = false;
  scene.camera.position = {0.0f, 0.0f, -0.12f};  // under the plane: sees its back
  ReferenceImage image = renderReference(scene, options);
  for (std::uint8_t m : image.mask) EXPECT_EQ(m, 0);
  scene.camera.position = {0.0f, 0.0f, 0.12f};
  scene.camera.far_m = 0.1f;  // the plane is 0.12 m away
  image = renderReference(scene, options);
  for (std::uint8_t m : image.mask) EXPECT_EQ(m, 0);
  scene.camera.far_m = 0.2f;
  image = renderReference(scene, options);
  EXPECT_EQ(image.mask[8 * 16 + 8], 255);
}

TEST(ReferenceRenderer, CacheHitReturnsTheIdenticalImageQuickly) {
  const Scene scene = litPlaneScene();
  ReferenceOptions options;
  options.width = 64;
  options.height = 40;
  options.sample_spacing_mm = 0.5;
  options.cache_dir = tempCacheDir("hit");
  const ReferenceImage first = renderReference(scene, options);
  EXPECT_FALSE(first.from_cache);
  EXPECT_TRUE(first.warnings.empty()) << first.warnings.front();
  ASSERT_TRUE(std::filesystem::exists(first.cache_path));
  const ReferenceImage second = renderReference(scene, options);
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(second.key, first.key);
  EXPECT_EQ(second.linear_rgb, first.linear_rgb);
  EXPECT_EQ(second.srgb_rgba, first.srgb_rgba);
  EXPECT_EQ(second.mask, first.mask);
  EXPECT_EQ(second.surface_samples, first.surface_samples);
  EXPECT_DOUBLE_EQ(second.compute_seconds, first.compute_seconds);
  EXPECT_LT(second.seconds, first.seconds);

  // Anything the image depends on changes the key; threads do not.
  Scene moved = scene;
  moved.lights[0].intensity = 1.3f;
  EXPECT_NE(referenceKey(moved, options), first.key);
  moved = scene;
  moved.camera.vertical_fov_deg = 41.0f;
  EXPECT_NE(referenceKey(moved, options), first.key);
  ReferenceOptions other = options;
  other.sample_spacing_mm = 0.6;
  EXPECT_NE(referenceKey(scene, other), first.key);
  other = options;
  other.threads = 1;
  EXPECT_EQ(referenceKey(scene, other), first.key);

  // A damaged file is recomputed, not trusted.
  std::filesystem::resize_file(first.cache_path, 100);
  const ReferenceImage third = renderReference(scene, options);
  EXPECT_FALSE(third.from_cache);
  EXPECT_EQ(third.srgb_rgba, first.srgb_rgba);
  std::filesystem::remove_all(options.cache_dir);
}

TEST(ReferenceRenderer, OneThreadAndTwoThreadsGiveTheSameImage) {
  const Scene scene = litPlaneScene();
  ReferenceOptions options;
  options.width = 32;
  options.height = 20;
  options.sample_spacing_mm = 1.0;
  options.use_cache = false;
  options.threads = 1;
  const ReferenceImage one = renderReference(scene, options);
  options.threads = 2;
  const ReferenceImage two = renderReference(scene, options);
  EXPECT_EQ(one.linear_rgb, two.linear_rgb);
}

TEST(ReferenceRenderer, RejectsOptionsOutOfRange) {
  const Scene scene = litPlaneScene();
  ReferenceOptions options;
  options.width = 0;
  EXPECT_THROW(renderReference(scene, options), std::invalid_argument);
  options = {};
  options.sample_spacing_mm = 0.0;
  EXPECT_THROW(renderReference(scene, options), std::invalid_argument);
}

TEST(ReferenceRenderer, SmallDefaultHeadIsFiniteAndRedDiffusesFurthest) {
  DefaultHeadOptions head;
  head.grid = 16;
  head.albedo_size = 64;
  head.kernel_map_size = 16;
  const Scene scene = makeDefaultHeadScene(head);
  ReferenceOptions options;
  options.width = 80;
  options.height = 48;
  options.sample_spacing_mm = 1.0;
  options.use_cache = false;
  const ReferenceImage image = renderReference(scene, options);
  options.scatter = false;  // the profile as a delta: no diffusion at all
  const ReferenceImage direct = renderReference(scene, options);
  EXPECT_EQ(direct.surface_samples, 0u);
  std::size_t covered = 0;
  glm::dvec3 change(0.0);
  for (std::size_t i = 0; i < image.mask.size(); ++i) {
    covered += image.mask[i] != 0;
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(image.linear_rgb[3 * i + c]));
      change[c] += std::abs(image.linear_rgb[3 * i + c] - direct.linear_rgb[3 * i + c]);
    }
  }
  EXPECT_GT(covered, image.mask.size() / 10);
  EXPECT_GT(image.surface_samples, 10000u);
  // Red keeps 0.55 of its weight in Gaussians wider than 1 mm, blue none: red moves most.
  EXPECT_GT(change.r, 3.0 * change.b);
  EXPECT_GT(change.r, 0.0);
}

TEST(ReferenceRenderer, MinifiedCheckerboardAveragesInLinearSpaceLikeAMipmap) {
  // A one-texel black/white checkerboard seen from afar: the sampler's mip levels average it
  // to linear 0.5 (sRGB 188), not to the sRGB midpoint 128 (linear 0.22).
  Scene scene = litPlaneScene();
  Image checker;
  checker.width = checker.height = 256;
  checker.channels = 3;
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x) {
      const std::uint8_t v = (x + y) % 2 ? 255 : 0;
      checker.pixels.insert(checker.pixels.end(), {v, v, v});
    }
  }
  SceneObject& plane = scene.objects[0];
  plane.material.base_color = checker;
  plane.material.base_color_factor = glm::vec4(1.0f);
  plane.material.specular_intensity = 0.0f;
  scene.lights[0].direction = {0.0f, 0.0f, 1.0f};
  scene.lights[0].color = glm::vec3(1.0f);
  scene.lights[0].intensity = 1.0f;
  scene.camera.position = {0.0f, 0.0f, 1.0f};  // the 80 mm plane spans ~12 of 24 pixels
  scene.camera.vertical_fov_deg = 10.0f;
  ReferenceOptions options;
  options.width = options.height = 24;
  options.sample_spacing_mm = 2.0;
  options.use_cache = false;
  const ReferenceImage image = renderReference(scene, options);
  for (int row = 9; row < 15; ++row) {
    for (int x = 9; x < 15; ++x) {
      const std::size_t i = static_cast<std::size_t>(row) * 24 + x;
      ASSERT_EQ(image.mask[i], 255);
      EXPECT_NEAR(image.linear_rgb[3 * i], 0.5, 1e-9) << x << ", " << row;
    }
  }
}

// --- the kernel-size map ---------------------------------------------------------------------

// The GPU's blur scales every radius by m = red * 255/128, so at m the profile's step response
// is skinProfileStepResponse(x / m). A 1x1 map is one multiplier everywhere: 255 (m = 1.992,
// the largest an 8-bit map holds; 2 itself is not representable) and 64 (m = 0.5).
TEST(ReferenceRenderer, KernelSizeMapScalesTheProfileAsTheGpuBlurDoes) {
  constexpr int kWidth = 120, kHeight = 2;
  Scene scene = test::halfShadowedPlaneScene(kWidth, kHeight);
  ReferenceOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.sample_spacing_mm = 0.25;
  options.use_cache = false;
  options.diffuse_only = true;
  const double lit = std::sqrt(0.5);  // N.L
  std::uint64_t previous_key = referenceKey(scene, options);
  for (const std::uint8_t red : {std::uint8_t{255}, std::uint8_t{64}}) {
    scene.objects[0].material.kernel_size_map = Image{1, 1, 1, {red}};
    const double m = red / 128.0;
    const ReferenceImage image = renderReference(scene, options);
    EXPECT_NE(image.key, previous_key);
    previous_key = image.key;
    int compared = 0;
    for (int x = 0; x < kWidth; ++x) {
      const double x_mm = test::halfShadowedPlaneXmm(x, kWidth);
      // Within 0.3 m mm of the edge the narrowest Gaussian (3 sigma = 0.24 m mm) is gathered
      // from 0.25 mm samples; beyond it every Gaussian sees the edge from one side only.
      if (std::abs(x_mm) < 0.3 * m) continue;
      const glm::dvec3 expected = lit * skinProfileStepResponse(x_mm / m);
      for (int row = 0; row < kHeight; ++row) {
        const std::size_t i = static_cast<std::size_t>(row) * kWidth + x;
        for (int c = 0; c < 3; ++c) {
          // 0.5% of the step: the 3-sigma cutoff renormalised (as the flat-plane diffusion
          // test bounds it).
          EXPECT_NEAR(image.linear_rgb[3 * i + c], expected[c], 0.005 * lit)
              << "m " << m << ", x " << x_mm << " mm, channel " << c;
        }
      }
      ++compared;
    }
    EXPECT_GT(compared, 100);
  }
}

// The cache key covers every option that changes the image and the sources that compute it.
TEST(ReferenceRenderer, TheCacheKeyCoversTheModesTheGpuMapAndTheKernelMap) {
  const Scene scene = test::halfShadowedPlaneScene(16, 16);
  const ReferenceOptions base;
  const std::uint64_t key = referenceKey(scene, base);
  ReferenceOptions o = base;
  o.scatter = false;
  EXPECT_NE(referenceKey(scene, o), key);
  o = base;
  o.diffuse_only = true;
  EXPECT_NE(referenceKey(scene, o), key);
  o = base;
  o.cutoff_sigmas = 4.0;
  EXPECT_NE(referenceKey(scene, o), key);
  o = base;
  o.delta_variance_mm2 = 0.02;
  EXPECT_NE(referenceKey(scene, o), key);
  o = base;
  o.exposure = 1.5f;
  EXPECT_NE(referenceKey(scene, o), key);
  o = base;
  o.background.g = 0.5f;
  EXPECT_NE(referenceKey(scene, o), key);
  // The GPU map: present, then each of its parts.
  auto map = std::make_shared<ShadowVisibilityMap>();
  map->light = 0;
  map->size = 2;
  map->depth = {0.5f, 0.5f, 0.5f, 0.5f};
  o = base;
  o.gpu_visibility = map;
  const std::uint64_t with_map = referenceKey(scene, o);
  EXPECT_NE(with_map, key);
  const auto changed = [&](const std::function<void(ShadowVisibilityMap&)>& change) {
    auto other = std::make_shared<ShadowVisibilityMap>(*map);
    change(*other);
    ReferenceOptions with = base;
    with.gpu_visibility = other;
    return referenceKey(scene, with);
  };
  EXPECT_EQ(changed([](ShadowVisibilityMap&) {}), with_map);
  EXPECT_NE(changed([](ShadowVisibilityMap& m) { m.depth[3] = 0.25f; }), with_map);
  EXPECT_NE(changed([](ShadowVisibilityMap& m) { m.world_to_shadow[3][0] = 0.1; }), with_map);
  EXPECT_NE(changed([](ShadowVisibilityMap& m) {
              m.hair_size = 1;
              m.hair_opacity_rgb = {0.1f, 0.2f, 0.3f};
            }),
            with_map);
  EXPECT_NE(changed([](ShadowVisibilityMap& m) { m.normal_offset_m = 1e-4; }), with_map);
  // The kernel-size map, and its contents.
  Scene mapped = scene;
  mapped.objects[0].material.kernel_size_map = Image{1, 1, 1, {128}};
  const std::uint64_t with_kernel = referenceKey(mapped, base);
  EXPECT_NE(with_kernel, key);
  mapped.objects[0].material.kernel_size_map->pixels[0] = 129;
  EXPECT_NE(referenceKey(mapped, base), with_kernel);
}

TEST(ReferenceRenderer, TheSourceHashIsASha256) {
  const std::string hash = referenceSourceHash();
  ASSERT_EQ(hash.size(), 64u) << hash;
  for (const char c : hash) EXPECT_TRUE(std::isxdigit(static_cast<unsigned char>(c))) << hash;
  EXPECT_NE(hash, std::string(64, '0'));
}

// The timing the issue asks for: the default head at 800x480 on this machine's cores.
// Run with --gtest_also_run_disabled_tests --gtest_filter='*DefaultHeadAt800x480*'.
TEST(ReferenceRenderer, DISABLED_DefaultHeadAt800x480) {
  const Scene scene = makeDefaultHeadScene();
  ReferenceOptions options;
  options.use_cache = false;
  const ReferenceImage image = renderReference(scene, options);
  std::size_t covered = 0;
  for (std::uint8_t m : image.mask) covered += m != 0;
  std::printf("default head %dx%d: %.1f s, %zu surface samples, %zu head pixels\n", image.width,
              image.height, image.compute_seconds, image.surface_samples, covered);
}

// --- ambient ---------------------------------------------------------------------------------

// A flat plane lit by the ambient alone, tilted against `up`: its irradiance is one constant,
// which diffuses to itself away from the edges, so each pixel there is albedo times the closed
// form ground + (sky - ground)(0.5 + 0.5 n.up), n = +z. No light: no specular.
Scene ambientPlaneScene(const glm::vec3& up) {
  Scene scene;
  SceneObject plane;
  plane.mesh = test::makePlaneMesh(0.08f, 8);
  plane.material.base_color_factor = glm::vec4(0.5f, 0.4f, 0.3f, 1.0f);
  scene.objects = {plane};
  scene.ambient.sky_irradiance = {0.9f, 0.7f, 0.5f};
  scene.ambient.ground_irradiance = {0.1f, 0.2f, 0.3f};
  scene.ambient.up = up;
  scene.camera.vertical_fov_deg = 10.0f;
  return scene;
}

double closedFormAmbient(double sky, double ground, double n_dot_up) {
  return ground + (sky - ground) * (0.5 + 0.5 * n_dot_up);
}

TEST(ReferenceRenderer, AmbientOnAFlatPlaneIsTheClosedForm) {
  ReferenceOptions options;
  options.width = options.height = 24;
  options.sample_spacing_mm = 2.0;
  options.use_cache = false;
  const glm::dvec3 albedo(0.5, 0.4, 0.3), sky(0.9, 0.7, 0.5), ground(0.1, 0.2, 0.3);
  for (const float degrees : {0.0f, 60.0f, 90.0f, 135.0f, 180.0f}) {
    const float a = static_cast<float>(degrees * kPi / 180.0);
    // Not unit length: the reference normalises `up` as the renderer does.
    const Scene scene = ambientPlaneScene(2.0f * glm::vec3(0.0f, std::sin(a), std::cos(a)));
    const ReferenceImage image = renderReference(scene, options);
    const double n_dot_up = std::cos(static_cast<double>(a));
    // The central 6x6 pixels see the middle 26 mm of the 80 mm plane, 27 mm from any edge:
    // beyond the widest Gaussian's 3-sigma gather (8.2 mm).
    for (int row = 9; row < 15; ++row) {
      for (int x = 9; x < 15; ++x) {
        const std::size_t i = static_cast<std::size_t>(row) * 24 + x;
        ASSERT_EQ(image.mask[i], 255);
        for (int c = 0; c < 3; ++c) {
          const double expected = albedo[c] * closedFormAmbient(sky[c], ground[c], n_dot_up);
          EXPECT_NEAR(image.linear_rgb[3 * i + c], expected, 1e-6 * expected)
              << degrees << " deg, pixel " << x << ", " << row << " channel " << c;
        }
      }
    }
  }
}

// glTF's occlusion scales the ambient by 1 + strength (sample - 1) and leaves the light alone.
TEST(ReferenceRenderer, OcclusionScalesTheAmbientOnly) {
  ReferenceOptions options;
  options.width = options.height = 24;
  options.sample_spacing_mm = 2.0;
  options.use_cache = false;
  Scene scene = ambientPlaneScene({0.0f, 0.0f, 1.0f});  // the plane faces the sky: E = sky
  DirectionalLight light;
  light.direction = {0.0f, 0.0f, 1.0f};
  light.intensity = 0.25f;
  scene.lights = {light};
  const ReferenceImage open = renderReference(scene, options);
  // A 1x1 occlusion map of 51/255 = 0.2 at strength 0.5: the ambient keeps 1 + 0.5 (0.2 - 1).
  scene.objects[0].material.occlusion_map = Image{1, 1, 1, {51}};
  scene.objects[0].material.occlusion_strength = 0.5f;
  const ReferenceImage occluded = renderReference(scene, options);
  EXPECT_NE(referenceKey(scene, options), open.key);
  const double kept = 1.0 + 0.5 * (51.0 / 255.0 - 1.0);
  const glm::dvec3 albedo(0.5, 0.4, 0.3), sky(0.9, 0.7, 0.5);
  for (int row = 9; row < 15; ++row) {
    for (int x = 9; x < 15; ++x) {
      const std::size_t i = static_cast<std::size_t>(row) * 24 + x;
      for (int c = 0; c < 3; ++c) {
        // What the occlusion took away is exactly albedo * sky * (1 - kept): the light's
        // diffuse and the specular are in both images unchanged.
        const double removed = open.linear_rgb[3 * i + c] - occluded.linear_rgb[3 * i + c];
        EXPECT_NEAR(removed, albedo[c] * sky[c] * (1.0 - kept), 1e-6)
            << "pixel " << x << ", " << row << " channel " << c;
      }
    }
  }
}

// The cache must not hand back an image lit by another ambient.
TEST(ReferenceRenderer, TheCacheKeyCoversTheAmbient) {
  ReferenceOptions options;
  Scene scene = ambientPlaneScene({0.0f, 1.0f, 0.0f});
  const std::uint64_t base = referenceKey(scene, options);
  scene.ambient.sky_irradiance.g += 0.01f;
  const std::uint64_t sky = referenceKey(scene, options);
  scene.ambient.ground_irradiance.b += 0.01f;
  const std::uint64_t ground = referenceKey(scene, options);
  scene.ambient.up = {0.0f, 0.0f, 1.0f};
  const std::uint64_t up = referenceKey(scene, options);
  EXPECT_NE(base, sky);
  EXPECT_NE(sky, ground);
  EXPECT_NE(ground, up);
  EXPECT_NE(base, up);
}

}  // namespace
}  // namespace skin
