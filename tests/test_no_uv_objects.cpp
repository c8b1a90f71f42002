// Skin without a light-map unwrap (a glTF mesh with no UVs) under texture_space: it is left out
// of the texture-space passes and drawn by the final pass with the pre-integrated LUT, while
// skin with an unwrap beside it keeps the texture-space passes, and shadows fall on both.
//
// The scene: two 12 mm balls of skin side by side, the left one without UVs; one shadow-casting
// light from the right (a little from behind), so the right ball's shadow falls on the upper
// front of the left one. Which pixel shows which ball, its normal, and whether the right ball
// stands between it and the light, are worked out on the CPU by ray-sphere intersection.
//
// Then `skinrender render` on the Khronos samples without UVs (../shared/assets): exit 0, one
// warning, the mesh's pixels drawn; --strict refuses them with exit 2 and one line.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "base/image_io.hpp"
#include "gl_test_env.hpp"
#include "reference_test_scenes.hpp"
#include "render/renderer.hpp"
#include "scene/gltf_loader.hpp"
#include "test_scenes.hpp"

namespace skin {
namespace {

constexpr int kWidth = 192;
constexpr int kHeight = 96;
constexpr float kRadiusM = 0.012f;
const glm::vec3 kUvCentre(0.020f, 0.008f, 0.0f);      // the ball with UVs, on the right
const glm::vec3 kNoUvCentre(-0.020f, -0.008f, 0.0f);  // the ball without, on the left
const glm::vec3 kTowardsLight = glm::normalize(glm::vec3(1.0f, 0.0f, -0.2f));

// A ball of skin whose UVs, when it has them, fill u in [u_min, u_max] of the atlas: the two
// balls of the reference scene then have charts of their own, far enough apart (25 texels at
// 256^2) that no blur tap of one lands on the other.
SceneObject ball(glm::vec3 centre, bool uvs, float u_min, float u_max) {
  Mesh mesh = test::makeSphereMesh(kRadiusM, 48, 96);
  mesh.name = uvs ? "ball with uvs" : "ball without uvs";
  for (glm::vec2& uv : mesh.uv0) uv.x = u_min + uv.x * (u_max - u_min);
  if (!uvs) mesh.uv0.clear();
  SceneObject object = test::skinObject(std::move(mesh));
  object.material.base_color_factor = glm::vec4(0.8f, 0.6f, 0.5f, 1.0f);
  object.model = glm::translate(glm::mat4(1.0f), centre);
  return object;
}

// `left_uvs`: the left ball has an unwrap of its own too (the all-texture-space reference).
Scene twoBalls(bool left_uvs, bool shadow = true) {
  Scene scene;
  scene.objects = {ball(kUvCentre, true, 0.0f, 0.45f), ball(kNoUvCentre, left_uvs, 0.55f, 1.0f)};
  scene.lights = {test::light(kTowardsLight, 1.5f, shadow)};
  scene.ambient.sky_irradiance = glm::vec3(0.15f);
  scene.ambient.ground_irradiance = glm::vec3(0.05f);
  scene.camera.position = {0.0f, 0.0f, 0.09f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.vertical_fov_deg = 30.0f;
  scene.camera.near_m = 0.02f;
  scene.camera_from_file = true;
  return scene;
}

RenderSettings smallSettings(Technique technique) {
  RenderSettings s;
  s.technique = technique;
  s.width = kWidth;
  s.height = kHeight;
  s.light_map_size = 256;
  s.shadow_map_size = 512;
  s.msaa_samples = 1;
  return s;
}

// What the CPU knows about the surface a pixel centre sees.
struct PixelSurface {
  int ball = -1;          // 0: the ball with UVs, 1: the one without, -1: background
  double view_cos = 0.0;  // N.V
  double n_dot_l = 0.0;
  // How far the ray towards the light passes outside the other ball, in mm: negative when
  // it goes through it (shadowed), large when the other ball is behind.
  double shadow_clearance_mm = 1e9;
};

std::vector<PixelSurface> pixelSurfaces(const Camera& camera) {
  const glm::dvec3 eye(camera.position);
  const glm::dvec3 forward = glm::normalize(glm::dvec3(camera.target) - eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(camera.up)));
  const glm::dvec3 up = glm::cross(right, forward);
  const double tan_half = std::tan(glm::radians(static_cast<double>(camera.vertical_fov_deg)) / 2);
  const double aspect = static_cast<double>(kWidth) / kHeight;
  const glm::dvec3 centres[2] = {glm::dvec3(kUvCentre), glm::dvec3(kNoUvCentre)};
  const double r = kRadiusM;
  // Nearest hit distance along a unit ray, or -1.
  const auto hit = [&](glm::dvec3 origin, glm::dvec3 dir, glm::dvec3 c) {
    const glm::dvec3 oc = origin - c;
    const double b = glm::dot(oc, dir), q = glm::dot(oc, oc) - r * r;
    const double disc = b * b - q;
    if (disc <= 0.0) return -1.0;
    const double t = -b - std::sqrt(disc);
    return t > 0.0 ? t : -1.0;
  };
  std::vector<PixelSurface> surfaces(static_cast<std::size_t>(kWidth) * kHeight);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double ndc_x = 2.0 * (x + 0.5) / kWidth - 1.0;
      const double ndc_y = 1.0 - 2.0 * (y + 0.5) / kHeight;
      const glm::dvec3 dir =
          glm::normalize(forward + right * (ndc_x * tan_half * aspect) + up * (ndc_y * tan_half));
      PixelSurface& s = surfaces[static_cast<std::size_t>(y) * kWidth + x];
      double nearest = 1e9;
      for (int b = 0; b < 2; ++b) {
        const double t = hit(eye, dir, centres[b]);
        if (t < 0.0 || t > nearest) continue;
        nearest = t;
        const glm::dvec3 p = eye + t * dir;
        const glm::dvec3 n = glm::normalize(p - centres[b]);
        s.ball = b;
        s.view_cos = -glm::dot(n, dir);
        s.n_dot_l = glm::dot(n, glm::dvec3(kTowardsLight));
        const glm::dvec3 to_other = centres[1 - b] - p;
        const double along = glm::dot(to_other, glm::dvec3(kTowardsLight));
        if (along > 0.0) {
          const double miss = glm::length(to_other - along * glm::dvec3(kTowardsLight));
          s.shadow_clearance_mm = (miss - r) * 1000.0;
        }
      }
    }
  }
  return surfaces;
}

struct Render {
  std::vector<std::uint8_t> image;  // RGBA8, row 0 at the top
  std::vector<ObjectTechnique> techniques;
  FrameStats stats;
  FramePlan plan;
  std::vector<float> light_map;
};

// Largest difference over the RGB channels of the pixels of `ball`, away from its silhouette
// (N.V > 0.3: the curvature estimate and the edge differ by the neighbour pixels there).
int largestDifference(const Render& a, const Render& b, const std::vector<PixelSurface>& surfaces,
                      int ball, int* pixels) {
  int worst = 0;
  *pixels = 0;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    if (surfaces[i].ball != ball || surfaces[i].view_cos < 0.3) continue;
    ++*pixels;
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(int{a.image[4 * i + c]} - int{b.image[4 * i + c]}));
    }
  }
  return worst;
}

double meanRed(const Render& r, const std::vector<PixelSurface>& surfaces, int ball,
               bool (*select)(const PixelSurface&), int* pixels) {
  double sum = 0.0;
  *pixels = 0;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    if (surfaces[i].ball != ball || !select(surfaces[i])) continue;
    ++*pixels;
    sum += r.image[4 * i];
  }
  return *pixels ? sum / *pixels : 0.0;
}

class NoUvObjects : public test::GlTest {
 protected:
  Render render(const Scene& scene, Technique technique) {
    Renderer renderer(caps(), scene, smallSettings(technique));
    Render r;
    r.stats = renderer.renderFrame();
    r.image = renderer.finalImageRgba8();
    r.techniques = renderer.objectTechniques();
    r.plan = renderer.plan();
    r.light_map = renderer.lightMapLinear();
    return r;
  }
};

TEST_F(NoUvObjects, EachObjectIsToldWhichTechniqueItGets) {
  const Scene scene = twoBalls(false);
  const Render r = render(scene, Technique::kTextureSpace);
  ASSERT_EQ(r.techniques.size(), 2u);
  EXPECT_EQ(r.techniques[0].technique, Technique::kTextureSpace);
  EXPECT_EQ(r.techniques[1].technique, Technique::kPreintegrated);
  EXPECT_EQ(r.techniques[1].name, "ball without uvs");
  EXPECT_EQ(r.techniques[1].object, 1u);
  EXPECT_EQ(r.techniques[1].role, MeshRole::kSkin);
  EXPECT_EQ(r.stats.techniques.texture_space, 1);
  EXPECT_EQ(r.stats.techniques.preintegrated, 1);
  EXPECT_EQ(r.stats.techniques.plain, 0);
  EXPECT_GT(r.plan.light_map_size, 0);
  EXPECT_TRUE(r.plan.has(PassKind::kIrradiance));
  // Under the other techniques every skin object gets the global one.
  for (const Technique t : {Technique::kPlain, Technique::kPreintegrated}) {
    for (const SceneObject& object : scene.objects) EXPECT_EQ(objectTechnique(object, t), t);
  }
  SceneObject eye = scene.objects[1];
  eye.role = MeshRole::kOpaque;
  EXPECT_EQ(objectTechnique(eye, Technique::kTextureSpace), Technique::kPlain);
}

// The ball without UVs is drawn exactly as technique preintegrated draws it, shadow included;
// the ball with UVs exactly as when both balls have their own charts and both are texture-space.
// Same shader, same inputs: the tolerance is one 8-bit step.
TEST_F(NoUvObjects, TheBallWithoutUvsIsPreintegratedAndTheOtherTextureSpace) {
  const std::vector<PixelSurface> surfaces = pixelSurfaces(twoBalls(false).camera);
  const Render mixed = render(twoBalls(false), Technique::kTextureSpace);
  const Render preintegrated = render(twoBalls(false), Technique::kPreintegrated);
  const Render texture_space = render(twoBalls(true), Technique::kTextureSpace);
  ASSERT_EQ(mixed.image.size(), static_cast<std::size_t>(kWidth) * kHeight * 4);
  int pixels = 0;
  EXPECT_LE(largestDifference(mixed, preintegrated, surfaces, 1, &pixels), 1)
      << "the ball without UVs against technique preintegrated";
  EXPECT_GT(pixels, 1000);
  EXPECT_LE(largestDifference(mixed, texture_space, surfaces, 0, &pixels), 1)
      << "the ball with UVs against the all-texture-space render";
  EXPECT_GT(pixels, 1000);
  // Not a vacuous match: the two techniques draw each ball differently by more than the
  // tolerance (the blurred shadow edge, the terminator; 5 and 8 steps on llvmpipe).
  EXPECT_GE(largestDifference(mixed, texture_space, surfaces, 1, &pixels), 3);
  EXPECT_GE(largestDifference(mixed, preintegrated, surfaces, 0, &pixels), 3);
}

// The shadow map still shades the ball without UVs: where the other ball stands between it and
// the light (the ray towards the light passes 2 mm inside its rim or more), its lit side is
// dark; where the ray clears the rim by 2 mm, it is as bright as with a light that casts no
// shadow.
TEST_F(NoUvObjects, TheBallWithoutUvsIsShadowedByTheOther) {
  const std::vector<PixelSurface> surfaces = pixelSurfaces(twoBalls(false).camera);
  const Render shadowed = render(twoBalls(false), Technique::kTextureSpace);
  const Render unshadowed = render(twoBalls(false, false), Technique::kTextureSpace);
  const auto in_shadow = [](const PixelSurface& s) {
    return s.view_cos > 0.3 && s.n_dot_l > 0.4 && s.shadow_clearance_mm < -2.0;
  };
  const auto in_light = [](const PixelSurface& s) {
    return s.view_cos > 0.3 && s.n_dot_l > 0.4 && s.shadow_clearance_mm > 2.0;
  };
  int shadow_pixels = 0, light_pixels = 0, n = 0;
  const double shadow_red = meanRed(shadowed, surfaces, 1, in_shadow, &shadow_pixels);
  const double shadow_red_unshadowed = meanRed(unshadowed, surfaces, 1, in_shadow, &n);
  const double light_red = meanRed(shadowed, surfaces, 1, in_light, &light_pixels);
  const double light_red_unshadowed = meanRed(unshadowed, surfaces, 1, in_light, &n);
  std::printf(
      "ball without UVs, mean red: in shadow %.1f (%d px, %.1f unshadowed), lit %.1f (%d "
      "px, %.1f unshadowed)\n",
      shadow_red, shadow_pixels, shadow_red_unshadowed, light_red, light_pixels,
      light_red_unshadowed);
  ASSERT_GE(shadow_pixels, 30);
  ASSERT_GE(light_pixels, 30);
  EXPECT_LT(shadow_red, 0.6 * shadow_red_unshadowed);
  EXPECT_NEAR(light_red, light_red_unshadowed, 1.0);
}

// Without any unwrapped skin nothing texture-space runs: no light map is allocated at all, and
// the image is the preintegrated technique's.
TEST_F(NoUvObjects, WithoutAnyUnwrapNoLightMapIsAllocated) {
  Scene scene = twoBalls(false);
  scene.objects.erase(scene.objects.begin());  // only the ball without UVs
  Renderer renderer(caps(), scene, smallSettings(Technique::kTextureSpace));
  const FrameStats stats = renderer.renderFrame();
  EXPECT_EQ(renderer.plan().light_map_size, 0);
  EXPECT_FALSE(renderer.plan().has(PassKind::kIrradiance));
  EXPECT_TRUE(renderer.plan().has(PassKind::kShadow));
  EXPECT_TRUE(renderer.lightMapLinear().empty());
  EXPECT_FALSE(renderer.chartFill());
  EXPECT_EQ(stats.techniques.preintegrated, 1);
  EXPECT_EQ(stats.techniques.texture_space, 0);
  Renderer reference(caps(), scene, smallSettings(Technique::kPreintegrated));
  reference.renderFrame();
  // Only the final image and the shadow map: the same targets as technique preintegrated.
  EXPECT_EQ(renderer.renderTargetBytes(), reference.renderTargetBytes());
  EXPECT_EQ(renderer.finalImageRgba8(), reference.finalImageRgba8());
}

// Under plain the ball without UVs is drawn plain like everything else: the same image as the
// plain technique gives a scene where it had UVs.
TEST_F(NoUvObjects, UnderPlainItIsDrawnPlain) {
  const Render without = render(twoBalls(false), Technique::kPlain);
  const Render with = render(twoBalls(true), Technique::kPlain);
  ASSERT_EQ(without.techniques.size(), 2u);
  EXPECT_EQ(without.techniques[1].technique, Technique::kPlain);
  EXPECT_EQ(without.stats.techniques.plain, 2);
  EXPECT_EQ(without.image, with.image);
}

// --- skinrender on the Khronos samples without UVs (../shared/assets) ----------------------

struct CliRun {
  int exit_code = -1;
  std::string output;
};

CliRun runCli(const std::string& args) {
  const std::string command = std::string(SKINRENDER_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  CliRun run;
  std::array<char, 4096> buffer{};
  while (pipe && fgets(buffer.data(), buffer.size(), pipe)) run.output += buffer.data();
  const int status = pipe ? pclose(pipe) : -1;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::vector<std::string> linesWith(const std::string& text, const std::string& part) {
  std::vector<std::string> found;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find(part) != std::string::npos) found.push_back(line);
  }
  return found;
}

constexpr int kCliWidth = 96;
constexpr int kCliHeight = 72;

// Which pixels the scene's triangles cover, as the renderer's camera projects them: 1 inside a
// triangle by more than `margin_px`, -1 outside all by more than it, 0 near an edge.
std::vector<int> coverage(const Scene& scene, double margin_px) {
  const Camera& c = scene.camera;
  const glm::dmat4 view =
      glm::lookAt(glm::dvec3(c.position), glm::dvec3(c.target), glm::dvec3(c.up));
  const glm::dmat4 projection =
      glm::perspective(glm::radians(static_cast<double>(c.vertical_fov_deg)),
                       static_cast<double>(kCliWidth) / kCliHeight, static_cast<double>(c.near_m),
                       static_cast<double>(c.far_m));
  std::vector<double> distance(static_cast<std::size_t>(kCliWidth) * kCliHeight, -1e9);
  for (const SceneObject& object : scene.objects) {
    const glm::dmat4 to_clip = projection * view * glm::dmat4(object.model);
    std::vector<glm::dvec2> screen;
    for (const glm::vec3& p : object.mesh->positions) {
      const glm::dvec4 clip = to_clip * glm::dvec4(glm::dvec3(p), 1.0);
      screen.push_back({(clip.x / clip.w * 0.5 + 0.5) * kCliWidth,
                        (0.5 - clip.y / clip.w * 0.5) * kCliHeight});  // row 0 at the top
    }
    const auto& idx = object.mesh->indices;
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      const glm::dvec2 v[3] = {screen[idx[t]], screen[idx[t + 1]], screen[idx[t + 2]]};
      const double twice_area =
          (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
      if (!(std::abs(twice_area) > 1e-9)) continue;  // edge-on: covers nothing
      const double winding = twice_area > 0.0 ? 1.0 : -1.0;
      for (int y = 0; y < kCliHeight; ++y) {
        for (int x = 0; x < kCliWidth; ++x) {
          const glm::dvec2 p(x + 0.5, y + 0.5);
          // Distance to the nearest edge, positive inside (either winding).
          double inside = 1e9;
          for (int e = 0; e < 3; ++e) {
            const glm::dvec2 a = v[e], b = v[(e + 1) % 3];
            const double d =
                ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)) / glm::length(b - a);
            inside = std::min(inside, d * winding);
          }
          double& best = distance[static_cast<std::size_t>(y) * kCliWidth + x];
          best = std::max(best, inside);
        }
      }
    }
  }
  std::vector<int> result(distance.size(), 0);
  for (std::size_t i = 0; i < distance.size(); ++i) {
    result[i] = distance[i] > margin_px ? 1 : distance[i] < -margin_px ? -1 : 0;
  }
  return result;
}

class SharedSamplesWithoutUvs : public test::GlTest {
 protected:
  void SetUp() override {
    test::GlTest::SetUp();
    if (IsSkipped()) return;
    if (access((root_ + "/README.md").c_str(), R_OK) != 0) {
      // CI has the assets: there the test fails (tests/check_skips.py would fail the skip too).
      const char* ci = std::getenv("CI");
      if (ci && std::string(ci) == "true") FAIL() << root_ << " is absent, and CI=true";
      GTEST_SKIP() << root_ << " is absent: the third-party glTF files live outside the repo";
    }
    const char* platform = std::getenv("SKIN_TEST_PLATFORM");
    platform_ = platform && *platform ? platform : "egl";
  }
  std::string file(const std::string& rel) const { return root_ + "/" + rel; }
  std::string tempPath(const std::string& name) const {
    return "/tmp/skin_no_uv_" + std::to_string(getpid()) + "_" + name;
  }
  std::string root_ = SKIN_SHARED_ASSETS;
  std::string platform_;
};

const char* const kSamplesWithoutUvs[] = {
    "Box/glTF-Embedded/Box.gltf", "Triangle/glTF-Embedded/Triangle.gltf",
    "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf"};

TEST_F(SharedSamplesWithoutUvs, RenderWithOneWarningAndTheMeshDrawn) {
  for (const char* sample : kSamplesWithoutUvs) {
    SCOPED_TRACE(sample);
    const std::string png = tempPath("out.png"), stats = tempPath("stats.json");
    const CliRun run =
        runCli("render --platform " + platform_ + " --scene " + file(sample) + " --size " +
               std::to_string(kCliWidth) + "x" + std::to_string(kCliHeight) + " --out " + png +
               " --stats-json " + stats);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_EQ(linesWith(run.output,
                        "no TEXCOORD_0/TEXCOORD_1: no light-map unwrap, drawn with "
                        "the pre-integrated technique")
                  .size(),
              1u)
        << run.output;
    // The one other warning a sample may bring: SimpleSparseAccessor is 6 units across.
    const std::size_t warnings = linesWith(run.output, "warning:").size();
    EXPECT_EQ(warnings, std::string(sample).rfind("Simple", 0) == 0 ? 2u : 1u) << run.output;

    std::ifstream stats_file(stats);
    const nlohmann::json report = nlohmann::json::parse(stats_file);
    EXPECT_EQ(report["light_map_size"], 0);
    ASSERT_EQ(report["objects"].size(), 1u);
    EXPECT_EQ(report["objects"][0]["technique"], "preintegrated");
    EXPECT_EQ(report["objects"][0]["role"], "skin");
    EXPECT_EQ(report["technique_counts"]["preintegrated"], 1);
    EXPECT_EQ(report["technique_counts"]["texture-space"], 0);
    EXPECT_EQ(report["frames"][0]["technique_counts"]["preintegrated"], 1);

    DecodedImage image;
    std::string why;
    ASSERT_TRUE(readPngOrJpegFile(png, 4, &image, &why)) << why;
    ASSERT_EQ(image.width, kCliWidth);
    ASSERT_EQ(image.height, kCliHeight);
    // The same load the command did, projected on the CPU: inside the mesh the pixels differ
    // from the background, outside they are the background.
    const LoadResult loaded = loadGltfScene(file(sample));
    const std::vector<int> covered = coverage(loaded.scene, 1.5);
    const std::uint8_t* background = &image.pixels[0];
    int inside = 0, inside_drawn = 0, outside = 0, outside_drawn = 0;
    for (std::size_t i = 0; i < covered.size(); ++i) {
      if (covered[i] == 0) continue;
      bool drawn = false;
      for (int c = 0; c < 3; ++c) {
        drawn |= std::abs(int{image.pixels[4 * i + c]} - int{background[c]}) > 6;
      }
      if (covered[i] > 0) {
        ++inside;
        inside_drawn += drawn;
      } else {
        ++outside;
        outside_drawn += drawn;
      }
    }
    ASSERT_EQ(covered[0], -1) << "the corner the background is read at is outside the mesh";
    EXPECT_GT(inside, kCliWidth * kCliHeight / 20);
    EXPECT_EQ(inside_drawn, inside);
    EXPECT_EQ(outside_drawn, 0) << "of " << outside << " pixels outside the mesh";
    std::remove(png.c_str());
    std::remove(stats.c_str());
  }
}

TEST_F(SharedSamplesWithoutUvs, StrictRefusesThemWithExit2AndOneLine) {
  for (const char* sample : kSamplesWithoutUvs) {
    SCOPED_TRACE(sample);
    const std::string png = tempPath("strict.png");
    const CliRun run = runCli("render --platform " + platform_ + " --scene " + file(sample) +
                              " --strict --size 64x48 --out " + png);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    // Besides the platform and board lines every command prints first, one line: the refusal.
    std::vector<std::string> other;
    std::istringstream in(run.output);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("skinrender: platform ", 0) == 0 || line.rfind("skinrender: board ", 0) == 0) {
        continue;
      }
      other.push_back(line);
    }
    ASSERT_EQ(other.size(), 1u) << run.output;
    EXPECT_NE(other[0].find(file(sample) + ": mesh 0 primitive 0 (skin): no TEXCOORD_0"),
              std::string::npos)
        << other[0];
    EXPECT_NE(access(png.c_str(), F_OK), 0) << "no image is written";
  }
}

}  // namespace
}  // namespace skin
