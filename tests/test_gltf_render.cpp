// Loaded glTF scenes through the whole renderer: the default head written to .glb and loaded
// back renders the image the in-memory head renders, and every third-party file the assets
// README says should render does (finite light map, the object in frame, and for the scanned
// head a normal map that visibly changes the shading).
//
// SKIN_TEST_OUTPUT_DIR=<folder> also writes each final image there as a PNG, to look at.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "base/image_io.hpp"
#include "gl_test_env.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/gltf_writer.hpp"
#include "scene/mesh_tools.hpp"

namespace skin {
namespace {

constexpr int kWidth = 160;
constexpr int kHeight = 96;

RenderSettings smallSettings() {
  RenderSettings s;
  s.width = kWidth;
  s.height = kHeight;
  s.light_map_size = 256;
  s.shadow_map_size = 512;
  return s;
}

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/skin_gltf_render_XXXXXX";
    if (mkdtemp(tmpl)) path_ = tmpl;
  }
  ~TempDir() {
    if (!path_.empty()) std::system(("rm -rf '" + path_ + "'").c_str());
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = path_ + "/" + name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct Frame {
  std::vector<std::uint8_t> image;  // RGBA8, row 0 at the top
  std::vector<float> light_map;
};

void saveForLooking(const std::string& name, const Frame& frame) {
  const char* dir = std::getenv("SKIN_TEST_OUTPUT_DIR");
  if (!dir || !*dir) return;
  const char* platform = std::getenv("SKIN_TEST_PLATFORM");
  writePng(std::string(dir) + "/" + (platform ? platform : "egl") + "_" + name + ".png", kWidth,
           kHeight, 4, frame.image);
}

// Pixels that differ from the background (the uniform clear colour, read at a corner the
// framed object never reaches) by more than a rounding step.
int objectPixels(const std::vector<std::uint8_t>& image) {
  int count = 0;
  for (std::size_t i = 0; i < image.size(); i += 4) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(int{image[i + c]} - int{image[c]}) > 6) {
        ++count;
        break;
      }
    }
  }
  return count;
}

struct ImageDiff {
  double mean_abs = 0.0;  // over every RGB channel, in 8-bit steps
  int pixels_over_8 = 0;  // pixels with a channel more than 8 steps off
};

ImageDiff compare(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  ImageDiff d;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int e = std::abs(int{a[i + c]} - int{b[i + c]});
      sum += e;
      worst = std::max(worst, e);
    }
    if (worst > 8) ++d.pixels_over_8;
  }
  d.mean_abs = sum / (3.0 * static_cast<double>(a.size() / 4));
  return d;
}

// Mean |a - b| / mean |b| over the texels both light maps cover (alpha > 0), green channel.
double relativeLightMapDifference(const std::vector<float>& a, const std::vector<float>& b) {
  double diff = 0.0, sum = 0.0;
  for (std::size_t i = 0; i + 3 < a.size() && i + 3 < b.size(); i += 4) {
    if (a[i + 3] > 0.0f && b[i + 3] > 0.0f) {
      diff += std::abs(double{a[i + 1]} - b[i + 1]);
      sum += std::abs(double{b[i + 1]});
    }
  }
  const double rel = sum > 0.0 ? diff / sum : 0.0;
  std::printf("normal map: relative light-map difference %.4f\n", rel);
  return rel;
}

class GltfRenderTest : public test::GlTest {
 protected:
  Frame render(const Scene& scene) {
    Renderer renderer(caps(), scene, smallSettings());
    renderer.renderFrame();
    return {renderer.finalImageRgba8(), renderer.lightMapLinear()};
  }
};

TEST_F(GltfRenderTest, TheDefaultHeadRendersTheSameAfterAGlbRoundTrip) {
  const Scene head = makeDefaultHeadScene({24, 128, 64});
  TempDir dir;
  const std::string path = dir.path() + "/head.glb";
  GlbWriteOptions write;
  write.write_camera = true;  // the head's own camera, not a framing of its bounds
  writeGlb(head, path, write);
  const LoadResult loaded = loadGltfScene(path);
  EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front();
  const Frame original = render(head);
  const Frame back = render(loaded.scene);
  saveForLooking("roundtrip_original", original);
  saveForLooking("roundtrip_loaded", back);
  ASSERT_EQ(original.image.size(), back.image.size());
  const ImageDiff d = compare(original.image, back.image);
  EXPECT_LT(d.mean_abs, 0.5) << "mean |difference| in 8-bit steps";
  EXPECT_LE(d.pixels_over_8, kWidth * kHeight / 1000);
  EXPECT_GT(objectPixels(back.image), kWidth * kHeight / 8);
}

// --- the third-party files in ../shared/assets ---------------------------------------------

class SharedAssetRenderTest : public GltfRenderTest {
 protected:
  void SetUp() override {
    GltfRenderTest::SetUp();
    if (IsSkipped()) return;
    if (access((root_ + "/README.md").c_str(), R_OK) != 0) {
      GTEST_SKIP() << root_ << " is absent: the third-party glTF files live outside the repo";
    }
  }
  std::string file(const std::string& rel) const { return root_ + "/" + rel; }

  // One frame of `scene`: finite light map, the object in frame but not filling it.
  Frame renderAndCheck(const std::string& name, const Scene& scene) {
    const Frame f = render(scene);
    saveForLooking(name, f);
    for (std::size_t i = 0; i < f.light_map.size(); ++i) {
      if (!std::isfinite(f.light_map[i])) {
        ADD_FAILURE() << name << ": light-map value " << i << " is " << f.light_map[i];
        break;
      }
    }
    const int object = objectPixels(f.image);
    EXPECT_GT(object, kWidth * kHeight / 40) << name << ": the object is not in the frame";
    EXPECT_LT(object, kWidth * kHeight * 9 / 10) << name << ": the object fills the frame";
    return f;
  }

  std::string root_ = SKIN_SHARED_ASSETS;
};

TEST_F(SharedAssetRenderTest, LeePerrySmithRendersAndItsNormalMapShows) {
  TempDir dir;
  const std::string d = file("LeePerrySmith");
  LoadOptions o;
  o.asset_roots = {d};  // the side-car in the temporary folder names the scan's maps
  o.sidecar_path = dir.write("lps.skin.json", R"({"materials": {"Material.002": {
      "base_color": ")" + d + R"(/Map-COL.jpg",
      "normal": ")" + d + R"(/Infinite-Level_02_Tangent_SmoothUV.jpg",
      "specular": ")" + d + R"(/Map-SPEC.jpg", "flip_y": true}}})");
  const LoadResult r = loadGltfScene(file("LeePerrySmith/LeePerrySmith.glb"), o);
  ASSERT_EQ(r.scene.objects.size(), 1u);
  ASSERT_TRUE(r.scene.objects[0].material.normal_map);
  EXPECT_FALSE(r.scene.camera_from_file);
  const Frame mapped = renderAndCheck("LeePerrySmith", r.scene);
  Scene flat = r.scene;
  flat.objects[0].material.normal_map.reset();
  const Frame plain = renderAndCheck("LeePerrySmith_no_normal_map", flat);
  // The scan's normal map carries wrinkles and pores the 9k-vertex mesh does not. At 160x96
  // the head is ~50 pixels tall and the final image shows little of them; the light map
  // (irradiance in texture space, 256², after the diffusion blur, which softens them as skin
  // does: ~3% mean relative change here) shows them at its own resolution; a flat map
  // (128, 128, 255) changes it by ~0.5% (8-bit rounding of the decoded normal).
  const ImageDiff diff = compare(mapped.image, plain.image);
  EXPECT_GT(diff.mean_abs, 0.05) << "the normal map does not change the image";
  EXPECT_GT(diff.pixels_over_8, 0);
  EXPECT_GT(relativeLightMapDifference(mapped.light_map, plain.light_map), 0.015);
  Scene flat_map = r.scene;  // the control: a map that says "no change"
  flat_map.objects[0].material.normal_map = Image{1, 1, 3, {128, 128, 255}};
  EXPECT_LT(relativeLightMapDifference(render(flat_map).light_map, plain.light_map), 0.01);
}

TEST_F(SharedAssetRenderTest, TexturedSamplesRender) {
  for (const char* f : {"Duck/Duck.glb", "BoxTextured/glTF-Binary/BoxTextured.glb",
                        "BoxTextured/glTF-Embedded/BoxTextured.gltf",
                        "BoxTextured/glTF/BoxTextured.gltf", "Cube/Cube.gltf"}) {
    SCOPED_TRACE(f);
    const LoadResult r = loadGltfScene(file(f));
    std::string name = f;
    for (char& c : name) {
      if (c == '/' || c == '.') c = '_';
    }
    renderAndCheck(name, r.scene);
  }
}

}  // namespace
}  // namespace skin
