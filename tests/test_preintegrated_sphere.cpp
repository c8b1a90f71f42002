// Pre-integrated skin against the CPU reference on a known-answer sphere: a 15 mm ball of skin
// (about a fingertip or a nose tip, where curvature scattering is strong), one directional light,
// no ambient, no specular. The scattering error isolates what the technique adds:
//
//   scatter_error[c] = ‖(gpu[c] − gpu_plain[c]) − (ref[c] − ref_noscatter[c])‖₂
//                      / ‖ref[c] − ref_noscatter[c]‖₂
//
// over the sphere's pixels, on linear diffuse-only images. 0: the LUT adds exactly the light the
// profile moves; 1: no better than no scattering at all.
//
// The LUT assumes a ring (a cylinder: curved across, straight along). A sphere also curves along,
// so on its lit interior the profile's second-order loss −v/r²·cos θ is twice the ring's
// −v/(2r²)·cos θ (a 2-D integral over the 15 mm sphere: red D − N·L is −0.0062 at N·L = 1 where
// the ring gives −0.0031), while at the terminator the two agree (0.0237 and 0.0238 at N·L = 0).
// That half the LUT cannot see is a floor under both kernels' errors here: an exact
// line-integrated ring LUT would still score about 0.31 in red on this view.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "gl_test_env.hpp"
#include "reference/reference_renderer.hpp"
#include "reference_test_scenes.hpp"
#include "render/renderer.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kImage = 128;
constexpr float kRadiusM = 0.015f;
const glm::vec3 kAlbedo(0.8f, 0.8f, 0.8f);

Scene sphereScene() {
  Scene scene;
  SceneObject sphere = test::skinObject(test::makeSphereMesh(kRadiusM, 128, 256));  // 0.37 mm
  sphere.material.base_color_factor = glm::vec4(kAlbedo, 1.0f);
  sphere.material.specular_intensity = 0.0f;
  scene.objects = {sphere};
  // From the right and a little above: the terminator crosses the visible disc at ~0.6 of its
  // radius, so lit skin, the terminator and the unlit side are all in view. A convex ball
  // shadows only itself, which N·L already does, so the light casts no shadow map.
  scene.lights = {test::light({1.0f, 0.3f, 0.8f}, 1.0f)};
  scene.camera.position = {0.0f, 0.0f, 0.1f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.vertical_fov_deg = 20.0f;  // the disc spans ~85% of the image
  scene.camera_from_file = true;
  return scene;
}

std::vector<float> gpuImage(const GlCapabilities& caps, const Scene& scene, Technique technique,
                            PreintegratedProfile profile) {
  RenderSettings settings;
  settings.technique = technique;
  settings.preintegrated_profile = profile;
  settings.diffuse_only = true;
  settings.width = settings.height = kImage;
  settings.shadow_map_size = 256;
  Renderer renderer(caps, scene, settings);
  renderer.renderFrame();
  return renderer.finalImageLinear(true);
}

ReferenceImage referenceImage(const Scene& scene, bool scatter) {
  ReferenceOptions options;
  options.width = options.height = kImage;
  options.sample_spacing_mm = 0.25;
  options.cutoff_sigmas = 4.0;  // the widest red lobe (σ = 2.7 mm) to 11 mm: a third of the ball
  options.scatter = scatter;
  options.diffuse_only = true;
  options.use_cache = false;
  return renderReference(scene, options);
}

struct ScatterError {
  glm::dvec3 error{0.0};
  glm::dvec3 denominator{0.0};  // ‖ref − ref_noscatter‖₂, per channel
};

class PreintegratedSphereTest : public test::GlTest {};

TEST_F(PreintegratedSphereTest, LineIntegratedLutScattersCloserToTheReferenceThanRadial) {
  const Scene scene = sphereScene();
  const ReferenceImage ref = referenceImage(scene, true);
  const ReferenceImage ref_flat = referenceImage(scene, false);
  const std::vector<float> plain =
      gpuImage(caps(), scene, Technique::kPlain, PreintegratedProfile::kLineIntegrated);
  const std::vector<float> line =
      gpuImage(caps(), scene, Technique::kPreintegrated, PreintegratedProfile::kLineIntegrated);
  const std::vector<float> radial =
      gpuImage(caps(), scene, Technique::kPreintegrated, PreintegratedProfile::kRadial);
  const std::size_t pixels = static_cast<std::size_t>(kImage) * kImage;
  ASSERT_EQ(ref.linear_rgb.size(), 3 * pixels);
  ASSERT_EQ(plain.size(), 3 * pixels);

  // The sphere's pixels, less a one-pixel rim: at the silhouette the shader's curvature (from
  // screen derivatives of the normal) straddles the background, and coverage differs by a pixel.
  std::vector<std::size_t> inside;
  for (int y = 1; y + 1 < kImage; ++y) {
    for (int x = 1; x + 1 < kImage; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * kImage + x;
      if (ref.mask[i] == 255 && ref.mask[i - 1] == 255 && ref.mask[i + 1] == 255 &&
          ref.mask[i - kImage] == 255 && ref.mask[i + kImage] == 255) {
        inside.push_back(i);
      }
    }
  }
  ASSERT_GT(inside.size(), 8000u);  // the disc is ~108 px across

  const auto scatterError = [&](const std::vector<float>& gpu) {
    glm::dvec3 num2(0.0), den2(0.0);
    for (std::size_t i : inside) {
      for (int c = 0; c < 3; ++c) {
        const double truth = double(ref.linear_rgb[3 * i + c]) - ref_flat.linear_rgb[3 * i + c];
        const double got = double(gpu[3 * i + c]) - plain[3 * i + c];
        num2[c] += (got - truth) * (got - truth);
        den2[c] += truth * truth;
      }
    }
    ScatterError e;
    for (int c = 0; c < 3; ++c) {
      e.denominator[c] = std::sqrt(den2[c]);
      e.error[c] = std::sqrt(num2[c] / den2[c]);
    }
    return e;
  };
  const ScatterError l = scatterError(line);
  const ScatterError r = scatterError(radial);
  std::printf("GL_RENDERER %s\n", caps().renderer.c_str());
  std::printf("scatter_error line-integrated r g b: %.4f %.4f %.4f\n", l.error.r, l.error.g,
              l.error.b);
  std::printf("scatter_error radial          r g b: %.4f %.4f %.4f\n", r.error.r, r.error.g,
              r.error.b);
  std::printf("denominator ||ref - ref_noscatter|| r g b: %.4f %.4f %.4f over %zu pixels\n",
              l.denominator.r, l.denominator.g, l.denominator.b, inside.size());

  // Plain must equal the no-scatter reference, or the numerator measures something else.
  double plain_diff2 = 0.0, flat2 = 0.0;
  for (std::size_t i : inside) {
    for (int c = 0; c < 3; ++c) {
      const double d = double(plain[3 * i + c]) - ref_flat.linear_rgb[3 * i + c];
      plain_diff2 += d * d;
      flat2 += double(ref_flat.linear_rgb[3 * i + c]) * ref_flat.linear_rgb[3 * i + c];
    }
  }
  EXPECT_LT(std::sqrt(plain_diff2 / flat2), 0.01);

  // Red when this was written (llvmpipe, EGL): 0.372 line-integrated, 0.855 radial (green 0.43
  // and 0.65; blue 1.41 both, its denominator 0.013 against red's 0.41: blue's scattering is
  // mostly below the reference's 0.25 mm sample spacing). The bound is 1.5 × 0.372.
  EXPECT_LT(l.error.r, r.error.r);
  EXPECT_LT(l.error.r, 0.56);
}

}  // namespace
}  // namespace skin
