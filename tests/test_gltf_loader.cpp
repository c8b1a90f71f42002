// The glTF loader on files generated here (every attribute / index / material case and
// every kind of bad input) and on the third-party files in ../shared/assets.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "base/image_io.hpp"
#include "scene/default_head.hpp"
#include "scene/gltf/accessor_bounds.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/gltf_writer.hpp"
#include "scene/mesh_tools.hpp"

namespace skin {
namespace {

using json = nlohmann::json;
constexpr float kPi = 3.14159265358979f;

std::string base64(const std::vector<std::uint8_t>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t n = (in[i] << 16) | (i + 1 < in.size() ? in[i + 1] << 8 : 0) |
                            (i + 2 < in.size() ? in[i + 2] : 0);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < in.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[n & 63] : '=';
  }
  return out;
}

std::vector<std::uint8_t> png(int w, int h, int comp, const std::vector<std::uint8_t>& px) {
  return encodePng(w, h, comp, px);
}

// A glTF document under construction: one buffer, views and accessors appended to it.
struct GltfFile {
  json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<std::uint8_t> bin;

  int view(const void* data, std::size_t size, std::size_t stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    if (stride) v["byteStride"] = stride;
    bin.insert(bin.end(), static_cast<const std::uint8_t*>(data),
               static_cast<const std::uint8_t*>(data) + size);
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size() - 1);
  }
  template <typename T>
  int accessor(const std::vector<T>& comps, int component_type, const char* type, std::size_t count,
               bool normalized = false) {
    json a = {{"bufferView", view(comps.data(), comps.size() * sizeof(T))},
              {"componentType", component_type},
              {"type", type},
              {"count", count}};
    if (normalized) a["normalized"] = true;
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size() - 1);
  }
  int floats(const std::vector<float>& v, const char* type, int n) {
    return accessor(v, 5126, type, v.size() / n);
  }
  int image(const std::vector<std::uint8_t>& png_bytes) {
    doc["images"].push_back(
        {{"bufferView", view(png_bytes.data(), png_bytes.size())}, {"mimeType", "image/png"}});
    doc["textures"].push_back({{"source", doc["images"].size() - 1}});
    return static_cast<int>(doc["textures"].size() - 1);
  }
  // One mesh, one primitive, one node.
  json& primitive(json attributes, int indices = -1, int material = -1) {
    json p = {{"attributes", attributes}};
    if (indices >= 0) p["indices"] = indices;
    if (material >= 0) p["material"] = material;
    doc["meshes"].push_back({{"primitives", json::array({p})}});
    doc["nodes"].push_back({{"mesh", doc["meshes"].size() - 1}});
    doc["scenes"] = json::array({{{"nodes", json::array()}}});
    for (std::size_t i = 0; i < doc["nodes"].size(); ++i) doc["scenes"][0]["nodes"].push_back(i);
    doc["scene"] = 0;
    return doc["meshes"].back()["primitives"][0];
  }
  std::string gltfText() const {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()},
                                 {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    return d.dump();
  }
  std::vector<std::uint8_t> glb() const {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()}}});
    std::string text = d.dump();
    while (text.size() % 4) text += ' ';
    std::vector<std::uint8_t> b = bin;
    while (b.size() % 4) b.push_back(0);
    std::vector<std::uint8_t> out;
    const auto u32 = [&](std::uint32_t v) {
      for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    };
    out.insert(out.end(), {'g', 'l', 'T', 'F'});
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + b.size()));
    u32(static_cast<std::uint32_t>(text.size()));
    u32(0x4E4F534Au);
    out.insert(out.end(), text.begin(), text.end());
    u32(static_cast<std::uint32_t>(b.size()));
    u32(0x004E4942u);
    out.insert(out.end(), b.begin(), b.end());
    return out;
  }
};

// A 0.2 m quad in the z = 0 plane with normals and UVs; `indices` picks the index type.
GltfFile quad(int index_type = 5123, bool with_normals = true) {
  GltfFile f;
  json attr;
  attr["POSITION"] = f.floats({0, 0, 0, 0.2f, 0, 0, 0.2f, 0.2f, 0, 0, 0.2f, 0}, "VEC3", 3);
  if (with_normals) attr["NORMAL"] = f.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  attr["TEXCOORD_0"] = f.floats({0, 1, 1, 1, 1, 0, 0, 0}, "VEC2", 2);
  int idx = -1;
  if (index_type == 5121)
    idx = f.accessor(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3}, 5121, "SCALAR", 6);
  if (index_type == 5123)
    idx = f.accessor(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}, 5123, "SCALAR", 6);
  if (index_type == 5125)
    idx = f.accessor(std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}, 5125, "SCALAR", 6);
  f.primitive(attr, idx);
  return f;
}

// Images no used material reads are not decoded: a material makes `texture` one that is.
void useAsBaseColor(GltfFile& f, int texture) {
  f.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", texture}}}}}}};
  f.doc["meshes"][0]["primitives"][0]["material"] = 0;
}

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/skin_gltf_test_XXXXXX";
    path_ = mkdtemp(tmpl);
  }
  ~TempDir() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = path_ + "/" + name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  std::string write(const std::string& name, const std::vector<std::uint8_t>& bytes) const {
    return write(name, std::string(bytes.begin(), bytes.end()));
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

LoadResult loadText(const std::string& text, const LoadOptions& options = {}) {
  return loadGltfSceneFromMemory(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(),
                                 "gen.gltf", "/nonexistent", options);
}
LoadResult loadBytes(const std::vector<std::uint8_t>& b, const LoadOptions& options = {}) {
  return loadGltfSceneFromMemory(b.data(), b.size(), "gen.glb", "/nonexistent", options);
}

// The message of the InputError `fn` throws (it must throw one, and nothing else).
std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
    return what;
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

#define EXPECT_MESSAGE(fn, ...)                                                     \
  do {                                                                              \
    const std::string msg_ = errorOf(fn);                                           \
    for (const char* part : {__VA_ARGS__}) {                                        \
      EXPECT_NE(msg_.find(part), std::string::npos) << part << " not in: " << msg_; \
    }                                                                               \
  } while (0)

// --- generated files: what loads ---------------------------------------------------------

TEST(GeneratedGltf, IndexTypes8_16_32AllGiveTheSameTriangles) {
  for (int type : {5121, 5123, 5125}) {
    const LoadResult r = loadText(quad(type).gltfText());
    ASSERT_EQ(r.scene.objects.size(), 1u);
    const Mesh& m = r.scene.objects[0].mesh;
    EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3})) << type;
    EXPECT_EQ(m.vertexCount(), 4u);
    EXPECT_EQ(r.scene.objects[0].role, MeshRole::kSkin);
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_FALSE(r.scene.camera_from_file);
  }
}

// A file without a camera or lights is framed and lit like the default head.
TEST(GeneratedGltf, NoCameraOrLightsGivesAFramedCameraAndTheDefaultRig) {
  const LoadResult r = loadText(quad().gltfText());
  EXPECT_FALSE(r.scene.camera_from_file);
  const Camera expect = frameBounds(worldBounds(r.scene), 30.0f, 1.0f);
  EXPECT_EQ(r.scene.camera.position, expect.position);
  EXPECT_EQ(r.scene.camera.target, glm::vec3(0.1f, 0.1f, 0.0f));  // the quad's centre
  EXPECT_GT(r.scene.camera.position.z, 0.1f);
  const std::vector<DirectionalLight> rig = defaultLightRig();
  ASSERT_EQ(r.scene.lights.size(), rig.size());
  for (std::size_t i = 0; i < rig.size(); ++i) {
    EXPECT_LT(glm::length(r.scene.lights[i].direction - rig[i].direction), 1e-6f);
    EXPECT_EQ(r.scene.lights[i].casts_shadow, rig[i].casts_shadow);
  }
}

// A file's camera behind the object, looking down +Z: the default key light still comes
// from the viewer's upper left front, which is now world (+x, +y, -z).
TEST(GeneratedGltf, TheDefaultRigTurnsWithTheFilesCamera) {
  GltfFile f = quad();
  f.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.01}}}}};
  f.doc["nodes"].push_back({{"camera", 0},
                            {"translation", {0.1, 0.1, -1.0}},
                            {"rotation", {0, 1, 0, 0}}});  // 180° about +Y
  f.doc["scenes"][0]["nodes"].push_back(1);
  const LoadResult r = loadText(f.gltfText());
  ASSERT_TRUE(r.scene.camera_from_file);
  const glm::vec3 key = defaultLightRig()[0].direction;
  ASSERT_FALSE(r.scene.lights.empty());
  EXPECT_LT(glm::length(r.scene.lights[0].direction - glm::vec3(-key.x, key.y, -key.z)), 1e-5f);
}

TEST(GeneratedGltf, TheDefaultRigIsTheDefaultHeadsLights) {
  const std::vector<DirectionalLight> rig = defaultLightRig();
  const Scene head = makeDefaultHeadScene({8, 16, 16});
  ASSERT_EQ(head.lights.size(), rig.size());
  for (std::size_t i = 0; i < rig.size(); ++i) {
    EXPECT_EQ(head.lights[i].direction, rig[i].direction);
    EXPECT_EQ(head.lights[i].color, rig[i].color);
    EXPECT_EQ(head.lights[i].intensity, rig[i].intensity);
    EXPECT_EQ(head.lights[i].casts_shadow, rig[i].casts_shadow);
  }
  EXPECT_TRUE(rig[0].casts_shadow);
  EXPECT_LT(rig[0].direction.x, 0.0f);  // from the left
  EXPECT_GT(rig[0].direction.y, 0.0f);  // above
}

TEST(GeneratedGltf, NonIndexedTrianglesGetSequentialIndices) {
  GltfFile f;
  f.primitive({{"POSITION", f.floats({0, 0, 0, 0.2f, 0, 0, 0, 0.2f, 0}, "VEC3", 3)},
               {"TEXCOORD_0", f.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2)}});
  EXPECT_EQ(loadText(f.gltfText()).scene.objects[0].mesh->indices,
            (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_MESSAGE([&] { loadText(quad(-1).gltfText()); }, "mesh 0 primitive 0",
                 "4 vertices (not indexed) is not a multiple of 3");
}

TEST(GeneratedGltf, GlbAndGltfLoadTheSame) {
  const GltfFile f = quad();
  const LoadResult a = loadText(f.gltfText());
  const LoadResult b = loadBytes(f.glb());
  EXPECT_EQ(a.scene.objects[0].mesh->positions, b.scene.objects[0].mesh->positions);
  EXPECT_EQ(a.scene.objects[0].mesh->uv0, b.scene.objects[0].mesh->uv0);
}

TEST(GeneratedGltf, NormalizedByteAndShortUvsAreScaled) {
  GltfFile f;
  json attr;
  attr["POSITION"] = f.floats({0, 0, 0, 0.2f, 0, 0, 0, 0.2f, 0}, "VEC3", 3);
  attr["TEXCOORD_0"] =
      f.accessor(std::vector<std::uint8_t>{0, 0, 255, 0, 0, 255, 0, 0}, 5121, "VEC2", 3, true);
  attr["TEXCOORD_1"] =
      f.accessor(std::vector<std::uint16_t>{0, 0, 65535, 0, 32768, 65535}, 5123, "VEC2", 3, true);
  f.primitive(attr);
  const Mesh m = loadText(f.gltfText()).scene.objects[0].mesh;
  EXPECT_EQ(m.uv0[1], glm::vec2(1, 0));
  EXPECT_EQ(m.uv0[2], glm::vec2(0, 1));
  EXPECT_NEAR(m.uv1[2].x, 0.5f, 1e-4f);
  EXPECT_EQ(&m.lightMapUv(), &m.uv1);  // a separate unwrap wins for the light map
}

TEST(GeneratedGltf, SparseAccessorWithoutBufferViewDisplacesVertices) {
  GltfFile f = quad();
  // POSITION: base from a view, sparse moves vertex 2 to (0.3, 0.3, 0.05).
  std::vector<std::uint16_t> idx = {2};
  std::vector<float> val = {0.3f, 0.3f, 0.05f};
  json& acc = f.doc["accessors"][0];
  acc["sparse"] = {{"count", 1},
                   {"indices", {{"bufferView", f.view(idx.data(), 2)}, {"componentType", 5123}}},
                   {"values", {{"bufferView", f.view(val.data(), 12)}}}};
  const Mesh m = loadText(f.gltfText()).scene.objects[0].mesh;
  EXPECT_EQ(m.positions[2], glm::vec3(0.3f, 0.3f, 0.05f));
  EXPECT_EQ(m.positions[1], glm::vec3(0.2f, 0, 0));
}

TEST(GeneratedGltf, NodeTransformsAreBakedIntoTheModelMatrix) {
  GltfFile f = quad();
  f.doc["nodes"] = json::array({{{"translation", {1, 0, 0}}, {"children", {1}}},
                                {{"mesh", 0},
                                 {"scale", {2, 2, 2}},
                                 {"rotation", {0, 0, std::sin(kPi / 4), std::cos(kPi / 4)}}}});
  f.doc["scenes"][0]["nodes"] = {0};
  const LoadResult r = loadText(f.gltfText());
  const glm::mat4 expect = glm::translate(glm::mat4(1), glm::vec3(1, 0, 0)) *
                           glm::rotate(glm::mat4(1), kPi / 2, glm::vec3(0, 0, 1)) *
                           glm::scale(glm::mat4(1), glm::vec3(2));
  for (int c = 0; c < 4; ++c) {
    for (int row = 0; row < 4; ++row) {
      EXPECT_NEAR(r.scene.objects[0].model[c][row], expect[c][row], 1e-5f);
    }
  }
  const Bounds b = worldBounds(r.scene);  // the quad (0..0.2)² rotated 90° and doubled
  EXPECT_NEAR(b.min.x, 0.6f, 1e-5f);
  EXPECT_NEAR(b.max.y, 0.4f, 1e-5f);
}

// A UV sphere as a glTF file without normals (or tangents).
GltfFile sphereFile(bool with_normal_map) {
  const int rings = 24, segs = 48;
  std::vector<float> pos, uv;
  std::vector<std::uint32_t> idx;
  for (int r = 0; r <= rings; ++r) {
    const float th = kPi * r / rings, st = r == 0 || r == rings ? 0.0f : std::sin(th);
    for (int s = 0; s <= segs; ++s) {
      const float ph = 2 * kPi * (s % segs) / segs;
      pos.insert(pos.end(),
                 {0.1f * st * std::cos(ph), 0.1f * std::cos(th), -0.1f * st * std::sin(ph)});
      uv.insert(uv.end(), {static_cast<float>(s) / segs, static_cast<float>(r) / rings});
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segs; ++s) {
      const std::uint32_t a = r * (segs + 1) + s, b = a + segs + 1;
      if (r != 0) idx.insert(idx.end(), {a, b, a + 1});
      if (r != rings - 1) idx.insert(idx.end(), {a + 1, b, b + 1});
    }
  }
  GltfFile f;
  json attr = {{"POSITION", f.floats(pos, "VEC3", 3)}, {"TEXCOORD_0", f.floats(uv, "VEC2", 2)}};
  int material = -1;
  if (with_normal_map) {
    const int tex = f.image(png(2, 2, 3, std::vector<std::uint8_t>(12, 128)));
    f.doc["materials"].push_back({{"normalTexture", {{"index", tex}, {"scale", 0.5}}}});
    material = 0;
  }
  f.primitive(attr, f.accessor(idx, 5125, "SCALAR", idx.size()), material);
  return f;
}

TEST(GeneratedGltf, MissingNormalsAreComputedSmoothOnASphere) {
  const LoadResult r = loadText(sphereFile(false).gltfText());
  const Mesh& m = r.scene.objects[0].mesh;
  float worst = 0;
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    worst = std::max(
        worst, std::acos(std::min(1.0f, glm::dot(m.normals[i], glm::normalize(m.positions[i])))));
  }
  EXPECT_LT(worst * 180 / kPi, 1.0f);
  EXPECT_TRUE(m.tangents.empty());  // no normal map, no tangents
}

TEST(GeneratedGltf, MissingTangentsAreComputedWhenANormalMapNeedsThem) {
  const LoadResult r = loadText(sphereFile(true).gltfText());
  const SceneObject& o = r.scene.objects[0];
  ASSERT_TRUE(o.material.normal_map);
  EXPECT_FLOAT_EQ(o.material.normal_scale, 0.5f);
  ASSERT_EQ(o.mesh->tangents.size(), o.mesh->vertexCount());
  for (std::size_t i = 49 * 2; i < 49 * 22; ++i) {  // away from the poles
    const glm::vec3 p = o.mesh->positions[i];
    const glm::vec3 dpdu = glm::normalize(glm::vec3(p.z, 0, -p.x));  // d/dφ of the sphere
    EXPECT_GT(glm::dot(glm::vec3(o.mesh->tangents[i]), dpdu), std::cos(4.0f * kPi / 180)) << i;
  }
}

TEST(GeneratedGltf, SrgbBaseColourPixelsAreKeptRaw) {
  GltfFile f = quad();
  const int tex = f.image(png(2, 1, 4, {128, 64, 32, 255, 10, 20, 30, 40}));
  f.doc["materials"].push_back({{"pbrMetallicRoughness",
                                 {{"baseColorTexture", {{"index", tex}}},
                                  {"baseColorFactor", {0.5, 0.25, 1, 1}},
                                  {"roughnessFactor", 0.8}}}});
  f.doc["meshes"][0]["primitives"][0]["material"] = 0;
  const Material m = loadBytes(f.glb()).scene.objects[0].material;
  ASSERT_TRUE(m.base_color);
  EXPECT_EQ(m.base_color->channels, 4);
  EXPECT_EQ(m.base_color->pixels, (std::vector<std::uint8_t>{128, 64, 32, 255, 10, 20, 30, 40}));
  EXPECT_EQ(m.base_color_factor, glm::vec4(0.5f, 0.25f, 1, 1));
  EXPECT_FLOAT_EQ(m.roughness, 0.8f);
}

TEST(GeneratedGltf, RoughnessIsTheFactorTimesTheMeanGreen) {
  GltfFile f = quad();
  const int tex = f.image(png(2, 1, 3, {0, 255, 0, 0, 0, 0}));  // mean G = 0.5
  f.doc["materials"].push_back(
      {{"pbrMetallicRoughness",
        {{"metallicRoughnessTexture", {{"index", tex}}}, {"roughnessFactor", 0.8}}}});
  f.doc["meshes"][0]["primitives"][0]["material"] = 0;
  EXPECT_NEAR(loadText(f.gltfText()).scene.objects[0].material.roughness, 0.4f, 1e-5f);
}

TEST(GeneratedGltf, KernelSizeMapFromExtrasOrDiffuseTransmission) {
  GltfFile f = quad();
  const int tex = f.image(png(1, 1, 4, {10, 20, 30, 200}));
  f.doc["materials"].push_back({{"extras", {{"skin_kernel_size_texture", tex}}}});
  f.doc["meshes"][0]["primitives"][0]["material"] = 0;
  Material m = loadText(f.gltfText()).scene.objects[0].material;
  ASSERT_TRUE(m.kernel_size_map);
  EXPECT_EQ(m.kernel_size_map->pixels, std::vector<std::uint8_t>{10});  // red
  f.doc["materials"][0] = {{"extensions",
                            {{"KHR_materials_diffuse_transmission",
                              {{"diffuseTransmissionTexture", {{"index", tex}}}}}}}};
  m = loadText(f.gltfText()).scene.objects[0].material;
  ASSERT_TRUE(m.kernel_size_map);
  EXPECT_EQ(m.kernel_size_map->pixels, std::vector<std::uint8_t>{200});  // alpha
}

TEST(GeneratedGltf, RolesFromAlphaModeExtrasAndSidecar) {
  GltfFile f = quad();
  f.doc["materials"].push_back({{"name", "hairMat"}, {"alphaMode", "BLEND"}});
  f.doc["meshes"][0]["primitives"][0]["material"] = 0;
  EXPECT_EQ(loadText(f.gltfText()).scene.objects[0].role, MeshRole::kHair);
  f.doc["materials"][0]["extras"] = {{"skin_role", "opaque"}};
  EXPECT_EQ(loadText(f.gltfText()).scene.objects[0].role, MeshRole::kOpaque);
  f.doc["materials"][0]["extras"] = {{"skin_role", "eyeball"}};
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "gen.gltf", "material 0", "skin_role");

  f.doc["materials"][0].erase("extras");
  TempDir dir;
  const std::string glb = dir.write("head.glb", f.glb());
  dir.write("head.glb.skin.json", R"({"materials": {"hairMat": {"role": "skin"}}})");
  EXPECT_EQ(loadGltfScene(glb).scene.objects[0].role, MeshRole::kSkin);
  LoadOptions no_sidecar;
  no_sidecar.use_sidecar = false;
  EXPECT_EQ(loadGltfScene(glb, no_sidecar).scene.objects[0].role, MeshRole::kHair);
}

TEST(GeneratedGltf, SidecarAttachesExternalImages) {
  TempDir dir;
  const std::string glb = dir.write("head.glb", quad().glb());
  dir.write("maps/col.png", std::vector<std::uint8_t>{});
  std::system(("mkdir -p '" + dir.path() + "/maps'").c_str());
  dir.write("maps/col.png", png(1, 1, 3, {200, 100, 50}));
  dir.write("maps/nrm.png", png(1, 1, 3, {128, 128, 255}));
  const std::string sc = dir.write("custom.json", R"({"meshes": {"*": {
      "base_color": "maps/col.png", "normal": "maps/nrm.png", "specular": "maps/col.png",
      "roughness": 0.3, "specular_intensity": 0.028}}, "colour": 1})");
  LoadOptions opt;
  opt.sidecar_path = sc;
  const LoadResult r = loadGltfScene(glb, opt);
  const SceneObject& o = r.scene.objects[0];
  ASSERT_TRUE(o.material.base_color && o.material.normal_map && o.material.specular_map);
  EXPECT_EQ(o.material.base_color->pixels, (std::vector<std::uint8_t>{200, 100, 50}));
  EXPECT_FLOAT_EQ(o.material.roughness, 0.3f);
  EXPECT_EQ(o.mesh->tangents.size(), 4u);  // the attached normal map needs them
  ASSERT_EQ(r.warnings.size(), 1u);        // the unknown key
  EXPECT_NE(r.warnings[0].find("colour"), std::string::npos);

  dir.write("bad.json", R"({"meshes": {"*": {"normal": "missing.png"}}})");
  opt.sidecar_path = dir.path() + "/bad.json";
  EXPECT_MESSAGE([&] { loadGltfScene(glb, opt); }, "bad.json", "missing.png", "normal");
}

// Maps made for v = 0 at the bottom row (three.js TextureLoader's flipY) are flipped on load,
// the same file unflipped where another entry does not ask for it.
TEST(GeneratedGltf, SidecarFlipYFlipsThatEntrysImages) {
  TempDir dir;
  const std::string glb = dir.write("head.glb", quad().glb());
  dir.write("col.png", png(1, 3, 1, {10, 20, 30}));  // rows top to bottom
  LoadOptions opt;
  opt.sidecar_path = dir.write("flip.json", R"({"meshes": {"*": {"base_color": "col.png",
      "specular": "col.png", "flip_y": true}}})");
  const Material m = loadGltfScene(glb, opt).scene.objects[0].material;
  EXPECT_EQ(m.base_color->pixels, (std::vector<std::uint8_t>{30, 20, 10}));
  EXPECT_EQ(m.specular_map->pixels, (std::vector<std::uint8_t>{30, 20, 10}));
  opt.sidecar_path = dir.write("plain.json", R"({"meshes": {"*": {"base_color": "col.png"}}})");
  EXPECT_EQ(loadGltfScene(glb, opt).scene.objects[0].material.base_color->pixels,
            (std::vector<std::uint8_t>{10, 20, 30}));
  opt.sidecar_path = dir.write("bad.json", R"({"meshes": {"*": {"flip_y": 1}}})");
  EXPECT_MESSAGE([&] { loadGltfScene(glb, opt); }, "bad.json", "flip_y is not true or false");
}

TEST(GeneratedGltf, CameraFromTheFileIsUsed) {
  GltfFile f = quad();
  f.doc["cameras"] = {{{"type", "perspective"},
                       {"perspective", {{"yfov", kPi / 6}, {"znear", 0.01}, {"zfar", 10}}}}};
  f.doc["nodes"].push_back({{"camera", 0}, {"translation", {0.1, 0.1, 1}}});
  f.doc["scenes"][0]["nodes"].push_back(1);
  const Scene s = loadText(f.gltfText()).scene;
  EXPECT_TRUE(s.camera_from_file);
  EXPECT_NEAR(s.camera.vertical_fov_deg, 30.0f, 1e-4f);
  EXPECT_NEAR(glm::length(s.camera.position - glm::vec3(0.1f, 0.1f, 1)), 0, 1e-5f);
  EXPECT_NEAR(glm::length(s.camera.target - glm::vec3(0.1f, 0.1f, 0)), 0, 1e-5f);
}

TEST(GeneratedGltf, CentimetreHeadsAreRescaledOrRefused) {
  GltfFile f = quad();
  f.doc["nodes"][0]["scale"] = {100, 100, 100};  // a 20-unit quad: centimetres
  const LoadResult r = loadText(f.gltfText());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("rescaled by 0.01"), std::string::npos) << r.warnings[0];
  EXPECT_NEAR(worldBounds(r.scene).max.x, 0.2f, 1e-5f);
  LoadOptions strict;
  strict.unit_policy = UnitPolicy::kReject;
  EXPECT_MESSAGE([&] { loadText(f.gltfText(), strict); }, "gen.gltf", "20 m across");
}

TEST(GeneratedGltf, NonTriangleModesAreSkippedWithAWarning) {
  GltfFile f = quad();
  json lines = f.doc["meshes"][0]["primitives"][0];
  lines["mode"] = 1;
  f.doc["meshes"][0]["primitives"].push_back(lines);
  const LoadResult r = loadText(f.gltfText());
  EXPECT_EQ(r.scene.objects.size(), 1u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("mesh 0 primitive 1: skipped: LINES"), std::string::npos);
  f.doc["meshes"][0]["primitives"].erase(0);
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "no triangle meshes");
}

TEST(GeneratedGltf, SomeDegenerateTrianglesAreDroppedWithAWarning) {
  GltfFile f = quad(-1);
  f.doc["meshes"][0]["primitives"][0]["indices"] =
      f.accessor(std::vector<std::uint16_t>{0, 1, 2, 0, 0, 1}, 5123, "SCALAR", 6);
  const LoadResult r = loadText(f.gltfText());
  EXPECT_EQ(r.scene.objects[0].mesh->triangleCount(), 1u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("dropped 1 degenerate"), std::string::npos);
}

// --- generated files: what is refused ------------------------------------------------------

TEST(BadInput, ContainerAndJsonErrors) {
  const std::vector<std::uint8_t> glb = quad().glb();
  EXPECT_MESSAGE(
      [&] {
        loadBytes({glb.begin(), glb.begin() + glb.size() / 2});
      },
      "gen.glb", "truncated GLB");
  EXPECT_MESSAGE([&] { loadBytes({glb.begin(), glb.begin() + 10}); }, "truncated GLB");
  std::vector<std::uint8_t> magic = glb;
  magic[3] = 'X';
  EXPECT_MESSAGE([&] { loadBytes(magic); }, "not a glTF file");
  std::vector<std::uint8_t> version = glb;
  version[4] = 1;
  EXPECT_MESSAGE([&] { loadBytes(version); }, "GLB container version 1");
  EXPECT_MESSAGE([&] { loadBytes({}); }, "empty");
  EXPECT_MESSAGE([&] { loadText("{\"asset\": {\"version\": \"2.0\"}, }"); }, "gen.gltf",
                 "JSON error", "line 1");
  EXPECT_MESSAGE(
      [&] { loadText("{\"a\": " + std::string(1000, '[') + std::string(1000, ']') + "}"); },
      "nested");
  EXPECT_MESSAGE([&] { loadGltfScene("/nonexistent/head.glb"); }, "/nonexistent/head.glb",
                 "cannot open", "No such file");
}

TEST(BadInput, RequiredExtensionsThisLoaderDoesNotDecode) {
  for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"}) {
    GltfFile f = quad();
    f.doc["extensionsRequired"] = {ext};
    EXPECT_MESSAGE([&] { loadBytes(f.glb()); }, "gen.glb", ext, "extensionsRequired");
  }
}

TEST(BadInput, AccessorsOutsideTheirBufferView) {
  GltfFile f = quad();
  f.doc["accessors"][0]["count"] = 5;
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "gen.gltf", "mesh 0 primitive 0",
                 "accessor 0 (POSITION)", "reads past the end of buffer view 0");
  f = quad();
  f.doc["accessors"][2]["byteOffset"] = 4;  // TEXCOORD_0
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "accessor 2 (TEXCOORD_0)", "buffer view 2");
  f = quad();
  f.doc["bufferViews"][1]["byteLength"] = 4000;
  EXPECT_MESSAGE([&] { loadBytes(f.glb()); }, "buffer view 1", "outside buffer 0");
  f = quad();
  f.doc["accessors"][0]["count"] = 4000000000.0;
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "accessor 0", "over the limit");
}

TEST(BadInput, DeclaredBufferLargerThanTheFile) {
  GltfFile f = quad();
  std::vector<std::uint8_t> glb = f.glb();
  json d = f.doc;
  d["buffers"] = json::array({{{"byteLength", 1u << 30}}});
  std::string text = d.dump();
  while (text.size() % 4) text += ' ';
  std::vector<std::uint8_t> out = {'g', 'l', 'T', 'F', 2, 0, 0, 0};
  const auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  u32(static_cast<std::uint32_t>(20 + text.size()));
  u32(static_cast<std::uint32_t>(text.size()));
  u32(0x4E4F534Au);
  out.insert(out.end(), text.begin(), text.end());
  EXPECT_MESSAGE([&] { loadBytes(out); }, "buffer 0", "byteLength", "GLB BIN chunk");
}

TEST(BadInput, IndexPastTheVertexCount) {
  GltfFile f = quad(-1);
  f.doc["meshes"][0]["primitives"][0]["indices"] =
      f.accessor(std::vector<std::uint32_t>{0, 1, 7}, 5125, "SCALAR", 3);
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "mesh 0 primitive 0", "(indices)", "index 7",
                 "vertex count 4");
}

TEST(BadInput, NanAndInfinitePositions) {
  GltfFile f;
  json attr = {{"POSITION", f.floats({0, 0, 0, NAN, 0, 0, 0, 1, 0}, "VEC3", 3)}};
  f.primitive(attr);
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "accessor 0 (POSITION) element 1",
                 "NaN or infinite");
}

TEST(BadInput, OnlyDegenerateTriangles) {
  GltfFile f;
  json attr = {{"POSITION", f.floats({0, 0, 0, 0.1f, 0, 0, 0.2f, 0, 0}, "VEC3", 3)},
               {"TEXCOORD_0", f.floats({0, 0, 0.5f, 0, 1, 0}, "VEC2", 2)}};
  f.primitive(attr);
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "mesh 0 primitive 0", "degenerate");
}

// --- light-map UVs outside [0,1] ---------------------------------------------------------

TEST(TiledUvs, AreRemappedForTheLightMapAndKeptForTheTextures) {
  GltfFile f = quad();
  std::vector<float> uv = {0, 1, 2, 1, 1, 0, 0, 0};
  f.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = f.floats(uv, "VEC2", 2);
  const LoadResult r = loadText(f.gltfText());
  const Mesh& m = r.scene.objects[0].mesh;
  EXPECT_EQ(m.uv0[1], glm::vec2(2, 1));     // textures tile as authored
  EXPECT_EQ(m.uv1[1], glm::vec2(1, 0.5f));  // the light map: (0..2, 0..1) fitted into [0,1]
  EXPECT_EQ(&m.lightMapUv(), &m.uv1);
  ASSERT_EQ(r.warnings.size(), 1u);  // one quad: no overlaps
  for (const char* part : {"gen.gltf: mesh 0 primitive 0 (skin): accessor 4 (TEXCOORD_0)",
                           "spans (0, 0)..(2, 1)", "remapped into [0,1]"}) {
    EXPECT_NE(r.warnings[0].find(part), std::string::npos) << part << " not in " << r.warnings[0];
  }
}

TEST(TiledUvs, ARejectPolicyRefusesThem) {
  GltfFile f = quad();
  std::vector<float> uv = {0, 1, 2, 1, 1, 0, 0, 0};
  f.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = f.floats(uv, "VEC2", 2);
  LoadOptions reject;
  reject.light_map_uvs = LightMapUvPolicy::kReject;
  EXPECT_MESSAGE([&] { loadText(f.gltfText(), reject); }, "accessor 4 (TEXCOORD_0) vertex 1",
                 "outside [0,1]");
}

TEST(TiledUvs, ASeparateLightMapSetIsTheOneRemapped) {
  GltfFile f = quad();
  json& attr = f.doc["meshes"][0]["primitives"][0]["attributes"];
  attr["TEXCOORD_0"] = f.floats({0, 3, 3, 3, 3, 0, 0, 0}, "VEC2", 2);  // tiles: left alone
  attr["TEXCOORD_1"] = f.floats({0, 0, 0, 0, 4, 0, 4, 4}, "VEC2", 2);
  const LoadResult r = loadText(f.gltfText());
  const Mesh& m = r.scene.objects[0].mesh;
  EXPECT_EQ(m.uv0[1], glm::vec2(3, 3));
  EXPECT_EQ(m.uv1[2], glm::vec2(1, 0));
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("accessor 5 (TEXCOORD_1)"), std::string::npos) << r.warnings[0];
}

// Two faces that repeat the same tile, as tiled boxes do: after the remap they share the
// light-map texels, which a second warning says.
TEST(TiledUvs, OverlappingChartsGetASecondWarning) {
  GltfFile f;
  json attr;
  attr["POSITION"] = f.floats({0, 0, 0,    0.2f, 0, 0,    0.2f, 0.2f, 0,    0, 0.2f, 0,  //
                               0, 0, 0.1f, 0.2f, 0, 0.1f, 0.2f, 0.2f, 0.1f, 0, 0.2f, 0.1f},
                              "VEC3", 3);
  attr["TEXCOORD_0"] = f.floats({0, 2, 2, 2, 2, 0, 0, 0, 0, 2, 2, 2, 2, 0, 0, 0}, "VEC2", 2);
  f.primitive(attr, f.accessor(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7}, 5123,
                               "SCALAR", 12));
  const LoadResult r = loadText(f.gltfText());
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[1].find("gen.gltf: mesh 0 primitive 0 (skin): the remapped light-map "
                               "charts overlap: 100% of the covered light-map texels"),
            std::string::npos)
      << r.warnings[1];
}

TEST(BadInput, NonFiniteUvsAreErrorsWhateverThePolicy) {
  for (float bad : {std::nanf(""), std::numeric_limits<float>::infinity()}) {
    GltfFile f = quad();
    f.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] =
        f.floats({0, 1, bad, 1, 1, 0, 0, 0}, "VEC2", 2);
    EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "mesh 0 primitive 0",
                   "accessor 4 (TEXCOORD_0) element 1", "NaN or infinite");
  }
}

// Skin without UVs is kept (the renderer draws it pre-integrated) with one warning; strict
// refuses it in one line, as every load did before.
TEST(BadInput, SkinWithoutUvsWarnsOrUnderStrictIsRefused) {
  GltfFile f;
  f.primitive({{"POSITION", f.floats({0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0}, "VEC3", 3)}});
  const LoadResult r = loadText(f.gltfText());
  ASSERT_EQ(r.scene.objects.size(), 1u);
  EXPECT_EQ(r.scene.objects[0].role, MeshRole::kSkin);
  EXPECT_TRUE(r.scene.objects[0].mesh->lightMapUv().empty());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "gen.gltf: mesh 0 primitive 0 (skin): no TEXCOORD_0/TEXCOORD_1: no light-map "
            "unwrap, drawn with the pre-integrated technique");
  LoadOptions strict;
  strict.strict = true;
  EXPECT_MESSAGE([&] { loadText(f.gltfText(), strict); }, "mesh 0 primitive 0 (skin)",
                 "no TEXCOORD_0", "needs a UV unwrap");
  f.doc["meshes"][0]["extras"] = {{"skin_role", "opaque"}};
  EXPECT_EQ(loadText(f.gltfText(), strict).scene.objects[0].role, MeshRole::kOpaque);
}

TEST(BadInput, MissingExternalImage) {
  TempDir dir;
  GltfFile f = quad();
  f.doc["images"] = {{{"uri", "gone.png"}}};
  f.doc["textures"] = {{{"source", 0}}};
  f.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  f.doc["meshes"][0]["primitives"][0]["material"] = 0;
  const std::string path = dir.write("a.gltf", f.gltfText());
  EXPECT_MESSAGE([&] { loadGltfScene(path); }, "a.gltf", "material 0 baseColorTexture",
                 "image 0 'gone.png'", "could not be loaded");
}

TEST(BadInput, HugeImageDimensionsAreRefusedBeforeDecoding) {
  // IHDR width and height (big endian) at bytes 16..23 claim `size` × `size` pixels.
  const auto claim = [](std::uint32_t size) {
    std::vector<std::uint8_t> p = png(1, 1, 3, {1, 2, 3});
    for (int at : {16, 20}) {
      for (int i = 0; i < 4; ++i) p[at + i] = static_cast<std::uint8_t>(size >> (24 - 8 * i));
    }
    GltfFile f = quad();
    useAsBaseColor(f, f.image(p));
    return f.glb();
  };
  LoadOptions small;
  small.max_image_pixels = 1000 * 1000;
  EXPECT_MESSAGE([&] { loadBytes(claim(2000), small); }, "gen.glb", "image 0",
                 "2000x2000 is over the limit");
  EXPECT_MESSAGE([&] { loadBytes(claim(100000)); }, "gen.glb", "image 0", "cannot decode");
}

// Both found by fuzz/: tinygltf reads an image's view unchecked, stb allocates a PNG
// chunk's declared length before reading it.
TEST(BadInput, ImageViewsOutsideTheBufferAndLyingPngChunks) {
  GltfFile f = quad();
  useAsBaseColor(f, f.image(png(1, 1, 3, {1, 2, 3})));
  f.doc["bufferViews"].back()["byteLength"] = 100000;
  EXPECT_MESSAGE([&] { loadBytes(f.glb()); }, "gen.glb", "image 0", "lies outside buffer 0");
  std::vector<std::uint8_t> p = png(1, 1, 3, {1, 2, 3});
  p[33] = 0x7F;  // the chunk after IHDR (IDAT) claims ~2 GB
  GltfFile g = quad();
  useAsBaseColor(g, g.image(p));
  EXPECT_MESSAGE([&] { loadBytes(g.glb()); }, "image 0", "truncated or corrupt PNG");
}

TEST(BadInput, NodeCyclesAndBadReferences) {
  GltfFile f = quad();
  f.doc["nodes"][0]["children"] = {0};
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "node 0", "cycle");
  f = quad();
  f.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 2;  // a VEC2 accessor
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "accessor 2 (NORMAL)", "VEC2", "VEC3");
}

TEST(BadInput, TinygltfErrorsBecomeOneLine) {
  GltfFile f = quad();
  f.doc["accessors"][0]["bufferView"] = 99;
  EXPECT_MESSAGE([&] { loadText(f.gltfText()); }, "gen.gltf: ");
}

// --- round trip ----------------------------------------------------------------------------

TEST(RoundTrip, AWrittenSceneLoadsBackTheSame) {
  Scene s;
  s.name = "rt";
  SceneObject skin;
  skin.mesh.edit().name = "face";
  skin.mesh.edit().positions = {{0, 0, 0}, {0.2f, 0, 0}, {0.2f, 0.2f, 0}, {0, 0.2f, 0}};
  skin.mesh.edit().normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  skin.mesh.edit().tangents = {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, -1}, {1, 0, 0, 1}};
  skin.mesh.edit().uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  skin.mesh.edit().uv1 = {{0, 0.5f}, {0.5f, 0.5f}, {0.5f, 0}, {0, 0}};
  skin.mesh.edit().indices = {0, 1, 2, 0, 2, 3};
  skin.material.name = "skinMat";
  skin.material.base_color = Image{2, 1, 3, {250, 200, 150, 10, 20, 30}};
  skin.material.normal_map = Image{1, 1, 3, {128, 128, 255}};
  skin.material.specular_map = Image{1, 1, 1, {77}};
  skin.material.kernel_size_map = Image{1, 2, 1, {5, 250}};
  skin.material.roughness = 0.4f;
  skin.material.specular_intensity = 0.028f;
  skin.material.normal_scale = 0.7f;
  skin.model = glm::translate(glm::mat4(1), glm::vec3(0, 0.1f, 0));
  SceneObject hair = skin;
  hair.mesh.edit().name = "hair";
  hair.role = MeshRole::kHair;
  hair.material.name = "hairMat";
  s.objects = {skin, hair};
  s.lights = {DirectionalLight{{0, 0.6f, 0.8f}, {1, 0.9f, 0.8f}, 3.0f, true}};
  s.camera.position = {0.1f, 0.1f, 0.8f};
  s.camera.target = {0.1f, 0.1f, 0};
  s.camera_from_file = true;

  TempDir dir;
  const std::string path = dir.path() + "/rt.glb";
  writeGlb(s, path);
  const LoadResult r = loadGltfScene(path);
  EXPECT_TRUE(r.warnings.empty());
  ASSERT_EQ(r.scene.objects.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const SceneObject& a = s.objects[i];
    const SceneObject& b = r.scene.objects[i];
    EXPECT_EQ(a.mesh->name, b.mesh->name);
    EXPECT_EQ(a.mesh->positions, b.mesh->positions);
    EXPECT_EQ(a.mesh->normals, b.mesh->normals);
    EXPECT_EQ(a.mesh->tangents, b.mesh->tangents);
    EXPECT_EQ(a.mesh->uv0, b.mesh->uv0);
    EXPECT_EQ(a.mesh->uv1, b.mesh->uv1);
    EXPECT_EQ(a.mesh->indices, b.mesh->indices);
    EXPECT_EQ(a.role, b.role);
    EXPECT_EQ(a.model, b.model);
    EXPECT_EQ(a.material.base_color->pixels, b.material.base_color->pixels);
    EXPECT_EQ(a.material.normal_map->pixels, b.material.normal_map->pixels);
    EXPECT_EQ(a.material.specular_map->pixels, b.material.specular_map->pixels);
    EXPECT_EQ(a.material.kernel_size_map->pixels, b.material.kernel_size_map->pixels);
    EXPECT_FLOAT_EQ(a.material.roughness, b.material.roughness);
    EXPECT_FLOAT_EQ(a.material.specular_intensity, b.material.specular_intensity);
    EXPECT_FLOAT_EQ(a.material.normal_scale, b.material.normal_scale);
  }
  ASSERT_EQ(r.scene.lights.size(), 1u);
  EXPECT_NEAR(glm::length(r.scene.lights[0].direction - s.lights[0].direction), 0, 1e-6f);
  EXPECT_EQ(r.scene.lights[0].casts_shadow, true);
  EXPECT_FLOAT_EQ(r.scene.lights[0].intensity, 3.0f);
  EXPECT_TRUE(r.scene.camera_from_file);
  EXPECT_NEAR(glm::length(r.scene.camera.position - s.camera.position), 0, 1e-5f);
  EXPECT_NEAR(glm::length(r.scene.camera.target - s.camera.target), 0, 1e-4f);
}

// --- limits before allocation: the budget, the caps, the folders ------------------------

// The accessor bounds of accessors.cpp with a 32-bit size type (what size_t is on armhf):
// 2^30 four-byte elements at offset 8 need 4 GiB + 4 bytes, which 32 bits wrap to 4.
TEST(AccessorBounds, A32BitWrapIsRefusedNotRead) {
  using U32 = std::uint32_t;
  EXPECT_TRUE((gltf::elementsFitInView<U32>(100, 8, 4, 23, 4)));   // ends at 8 + 88 + 4 = 100
  EXPECT_FALSE((gltf::elementsFitInView<U32>(100, 8, 4, 24, 4)));  // 104
  EXPECT_FALSE((gltf::elementsFitInView<U32>(100, 8, 4, 1u << 30, 4)));
  EXPECT_FALSE((gltf::elementsFitInView<U32>(0xFFFFFFFFu, 0xFFFFFFF0u, 4, 5, 4)));  // offset wraps
  EXPECT_FALSE((gltf::elementsEnd<U32>(8, 4, 1u << 30, 4)));
  EXPECT_EQ((gltf::elementsEnd<std::uint64_t>(8, 4, 1u << 30, 4)), (std::uint64_t{1} << 32) + 8);
  EXPECT_TRUE((gltf::viewFitsInBuffer<U32>(100, 60, 40)));
  EXPECT_FALSE((gltf::viewFitsInBuffer<U32>(100, 60, 41)));
  EXPECT_FALSE((gltf::viewFitsInBuffer<U32>(100, 0xFFFFFFF0u, 0x20u)));  // wraps to 16
}

TEST(MemoryBudget, TheDefaultIsAQuarterOfMemTotal) {
  const std::optional<std::size_t> quarter = memTotalQuarterBytes();
  ASSERT_TRUE(quarter) << "/proc/meminfo has no MemTotal";
  EXPECT_EQ(LoadOptions{}.memory_budget_bytes, *quarter);
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  meminfo >> key >> kib;
  ASSERT_EQ(key, "MemTotal:");
  // Capped at SIZE_MAX / 2 where size_t is 32 bits (armhf): a quarter of 24 GiB is no size_t.
  const std::uint64_t cap = std::numeric_limits<std::size_t>::max() / 2;
  EXPECT_EQ(*quarter, std::min<std::uint64_t>(kib / 4 * 1024, cap));
}

TEST(MemoryBudget, ASmallFileFitsAndTheSameFileIsRefusedUnderATinyBudget) {
  const std::string text = quad().gltfText();
  EXPECT_EQ(loadText(text).scene.objects.size(), 1u);
  LoadOptions tiny;
  tiny.memory_budget_bytes = 4096;
  // The JSON trees are the largest item of a small .gltf.
  EXPECT_MESSAGE([&] { loadText(text, tiny); }, "gen.gltf: needs ",
                 "over the memory budget of 0.0 MB", "the largest item: the JSON (");
}

// Images no used material references are never decoded, however large their header claims.
TEST(MemoryBudget, UnreferencedImagesAreNotDecoded) {
  std::vector<std::uint8_t> p = png(1, 1, 4, {1, 2, 3, 255});
  for (int i = 0; i < 4; ++i) {
    p[16 + i] = static_cast<std::uint8_t>(16384u >> (24 - 8 * i));
    p[20 + i] = static_cast<std::uint8_t>(16384u >> (24 - 8 * i));
  }
  GltfFile f = quad();
  f.image(p);  // a texture, no material reads it
  LoadOptions small;
  small.memory_budget_bytes = 64u << 20;
  EXPECT_EQ(loadBytes(f.glb(), small).scene.objects.size(), 1u);
  f.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  f.doc["meshes"][0]["primitives"][0]["material"] = 0;
  EXPECT_MESSAGE([&] { loadBytes(f.glb(), small); }, "gen.glb", "over the memory budget",
                 "image 0 (16384x16384x4 decoded, 4 copies)");
}

TEST(MemoryBudget, InstancesCountTheirCopies) {
  GltfFile f = quad();
  LoadOptions o;
  o.max_scene_objects = 3;
  for (int i = 1; i < 4; ++i) {
    f.doc["nodes"].push_back({{"mesh", 0}});
    f.doc["scenes"][0]["nodes"].push_back(i);
  }
  EXPECT_MESSAGE([&] { loadText(f.gltfText(), o); }, "gen.gltf", "the scene has 4 objects",
                 "over the limit of 3");
  o.max_scene_objects = 4;
  EXPECT_EQ(loadText(f.gltfText(), o).scene.objects.size(), 4u);
}

// The fuzzer's slow input (2,000 nodes placing one mesh whose UVs need remapping): each
// primitive is decoded, remapped and checked once, and every instance shares that one mesh,
// so the overlap check and its warning happen once, not 2,000 times.
TEST(Instancing, InstancesShareOneFinishedMesh) {
  GltfFile f = quad();
  std::vector<float> uv = {0, 1, 2, 1, 1, 0, 0, 0};
  f.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = f.floats(uv, "VEC2", 2);
  for (int i = 1; i < 2000; ++i) {
    f.doc["nodes"].push_back({{"mesh", 0}, {"translation", {0.0005 * i, 0, 0}}});
    f.doc["scenes"][0]["nodes"].push_back(i);
  }
  const LoadResult r = loadText(f.gltfText());
  ASSERT_EQ(r.scene.objects.size(), 2000u);
  EXPECT_EQ(r.warnings.size(), 1u);  // the remap, once
  for (const SceneObject& o : r.scene.objects) {
    EXPECT_TRUE(o.mesh.sharesDataWith(r.scene.objects[0].mesh));
  }
  EXPECT_EQ(r.scene.objects[0].mesh->uv1[1], glm::vec2(1, 0.5f));
  EXPECT_NE(r.scene.objects[1].model, r.scene.objects[2].model);
  // Editing one object's mesh copies it first: the others keep theirs.
  Scene copy = r.scene;
  copy.objects[5].mesh.edit().positions[0] = glm::vec3(9.0f);
  EXPECT_FALSE(copy.objects[5].mesh.sharesDataWith(copy.objects[6].mesh));
  EXPECT_EQ(copy.objects[6].mesh->positions[0], glm::vec3(0.0f));
  EXPECT_EQ(r.scene.objects[5].mesh->positions[0], glm::vec3(0.0f));
}

TEST(AssetFolders, UrisInsideTheFolderLoadAndEscapesAreRefusedByName) {
  TempDir dir;
  std::system(("mkdir -p '" + dir.path() + "/sub'").c_str());
  GltfFile f = quad();
  json d = f.doc;
  d["buffers"] = json::array({{{"byteLength", f.bin.size()}, {"uri", "sub/../sub/q%20uad.bin"}}});
  dir.write("sub/q uad.bin", f.bin);
  const std::string inside = dir.write("inside.gltf", d.dump());
  EXPECT_EQ(loadGltfScene(inside).scene.objects.size(), 1u);
  d["buffers"][0]["uri"] = "../" + dir.path().substr(dir.path().rfind('/') + 1) + "x/q.bin";
  const std::string sibling = dir.write("sibling.gltf", d.dump());  // a folder sharing a prefix
  EXPECT_MESSAGE([&] { loadGltfScene(sibling); }, "sibling.gltf", "buffer 0: URI '../",
                 "outside the model's folder");
  // An asset root allows a folder explicitly.
  TempDir other;
  other.write("q.bin", f.bin);
  d["buffers"][0]["uri"] = "../" + other.path().substr(other.path().rfind('/') + 1) + "/q.bin";
  const std::string outside = dir.write("outside.gltf", d.dump());
  EXPECT_MESSAGE([&] { loadGltfScene(outside); }, "outside.gltf", "outside the model's folder");
  LoadOptions roots;
  roots.asset_roots = {other.path()};
  EXPECT_EQ(loadGltfScene(outside, roots).scene.objects.size(), 1u);
}

// --- the third-party files in ../shared/assets ---------------------------------------------

class SharedAssets : public ::testing::Test {
 protected:
  void SetUp() override {
    if (access((root_ + "/README.md").c_str(), R_OK) != 0) {
      GTEST_SKIP() << root_ << " is absent: the third-party glTF files live outside the repo";
    }
  }
  std::string file(const std::string& rel) const { return root_ + "/" + rel; }
  std::string root_ = SKIN_SHARED_ASSETS;
};

LoadOptions opaque(TempDir& dir) {
  LoadOptions o;
  o.sidecar_path = dir.write("opaque.skin.json", R"({"meshes": {"*": {"role": "opaque"}}})");
  return o;
}

TEST_F(SharedAssets, LeePerrySmithLoadsWithItsSideMaps) {
  TempDir dir;
  const std::string d = file("LeePerrySmith");
  LoadOptions o;
  o.asset_roots = {d};  // the side-car in the temporary folder names the scan's maps
  o.sidecar_path = dir.write("lps.skin.json",
                             R"({"materials": {"Material.002": {
      "base_color": ")" + d + R"(/Map-COL.jpg", "normal": ")" +
                                 d + R"(/Infinite-Level_02_Tangent_SmoothUV.jpg", "specular": ")" +
                                 d + R"(/Map-SPEC.jpg", "flip_y": true}}})");
  const LoadResult r = loadGltfScene(file("LeePerrySmith/LeePerrySmith.glb"), o);
  ASSERT_EQ(r.scene.objects.size(), 1u);
  const SceneObject& head = r.scene.objects[0];
  EXPECT_EQ(head.mesh->vertexCount(), 9279u);
  EXPECT_EQ(head.mesh->triangleCount(), 53052u / 3);
  EXPECT_EQ(head.role, MeshRole::kSkin);
  ASSERT_TRUE(head.material.base_color && head.material.normal_map && head.material.specular_map);
  EXPECT_EQ(head.material.base_color->width, 1024);
  EXPECT_EQ(head.mesh->tangents.size(), 9279u);  // computed for the attached normal map
  const Bounds b = worldBounds(r.scene);         // 8.6 units across: rescaled to a head
  EXPECT_NEAR(std::max({b.max.x - b.min.x, b.max.y - b.min.y, b.max.z - b.min.z}), 0.25f, 1e-3f);
  EXPECT_FALSE(r.scene.camera_from_file);
}

TEST_F(SharedAssets, TexturedSamplesLoad) {
  const LoadResult duck = loadGltfScene(file("Duck/Duck.glb"));
  EXPECT_EQ(duck.scene.objects[0].mesh->vertexCount(), 2399u);
  EXPECT_TRUE(duck.scene.objects[0].material.base_color);
  EXPECT_TRUE(duck.scene.camera_from_file);
  LoadOptions reject;
  reject.light_map_uvs = LightMapUvPolicy::kReject;
  // The box and cube UVs tile (0..6, -1..1): remapped for the light map, with a warning.
  for (const char* f :
       {"BoxTextured/glTF-Binary/BoxTextured.glb", "BoxTextured/glTF-Embedded/BoxTextured.gltf",
        "BoxTextured/glTF/BoxTextured.gltf", "Cube/Cube.gltf"}) {
    const LoadResult r = loadGltfScene(file(f));
    ASSERT_EQ(r.scene.objects.size(), 1u) << f;
    const SceneObject& o = r.scene.objects[0];
    EXPECT_TRUE(o.material.base_color) << f;
    EXPECT_EQ(o.material.base_color->width, std::string(f) == "Cube/Cube.gltf" ? 512 : 211);
    EXPECT_FALSE(firstUvOutsideUnitSquare(o.mesh->lightMapUv())) << f;
    EXPECT_TRUE(firstUvOutsideUnitSquare(o.mesh->uv0)) << f << ": the textures still tile";
    ASSERT_FALSE(r.warnings.empty()) << f;
    EXPECT_NE(r.warnings[0].find("(TEXCOORD_0) spans"), std::string::npos) << r.warnings[0];
    EXPECT_MESSAGE([&] { loadGltfScene(file(f), reject); }, f, "outside [0,1]");
  }
  const LoadResult cube = loadGltfScene(file("Cube/Cube.gltf"));
  EXPECT_EQ(cube.scene.objects[0].mesh->tangents.size(), 36u);  // from the file
}

TEST_F(SharedAssets, UntexturedSamplesAreSkinWithAWarningOrUnderStrictNeedTheOpaqueRole) {
  TempDir dir;
  LoadOptions strict;
  strict.strict = true;
  for (const char* f : {"Box/glTF-Embedded/Box.gltf", "Triangle/glTF-Embedded/Triangle.gltf",
                        "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf"}) {
    const LoadResult skin = loadGltfScene(file(f));
    EXPECT_EQ(skin.scene.objects[0].role, MeshRole::kSkin) << f;
    EXPECT_EQ(std::count_if(skin.warnings.begin(), skin.warnings.end(),
                            [](const std::string& w) {
                              return w.find("no light-map unwrap") != std::string::npos;
                            }),
              1)
        << f;
    EXPECT_MESSAGE([&] { loadGltfScene(file(f), strict); }, f, "needs a UV unwrap");
    LoadOptions opaque_strict = opaque(dir);
    opaque_strict.strict = true;
    const LoadResult r = loadGltfScene(file(f), opaque_strict);
    EXPECT_EQ(r.scene.objects[0].role, MeshRole::kOpaque) << f;
    EXPECT_EQ(r.scene.objects[0].mesh->normals.size(), r.scene.objects[0].mesh->vertexCount());
  }
  const Mesh tri = loadGltfScene(file("Triangle/glTF-Embedded/Triangle.gltf"), opaque(dir))
                       .scene.objects[0]
                       .mesh;
  EXPECT_EQ(tri.vertexCount(), 3u);
  EXPECT_NEAR(tri.normals[0].z, 1.0f, 1e-6f);  // computed: the triangle faces +z
}

TEST_F(SharedAssets, SparsePositionsAreApplied) {
  TempDir dir;
  LoadOptions o = opaque(dir);
  o.unit_policy = UnitPolicy::kKeep;
  const Mesh m =
      loadGltfScene(file("SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf"), o)
          .scene.objects[0]
          .mesh;
  ASSERT_EQ(m.vertexCount(), 14u);
  // The sparse block moves vertices 8, 10, 12 from (1,1), (3,1), (5,1) to (1,2), (3,3), (5,4).
  EXPECT_EQ(m.positions[8], glm::vec3(1, 2, 0));
  EXPECT_EQ(m.positions[10], glm::vec3(3, 3, 0));
  EXPECT_EQ(m.positions[12], glm::vec3(5, 4, 0));
  EXPECT_EQ(m.positions[0], glm::vec3(0, 0, 0));
}

TEST_F(SharedAssets, BrokenFilesAreRefusedInOneLine) {
  EXPECT_MESSAGE([&] { loadGltfScene(file("BoxDraco/Box-draco.glb")); }, "Box-draco.glb",
                 "KHR_draco_mesh_compression");
  for (const char* f : {"integer-out-of-bounds.gltf", "invalid-buffer-index.gltf",
                        "invalid-buffer-view-index.gltf", "invalid-primitive-indices.gltf"}) {
    EXPECT_MESSAGE([&] { loadGltfScene(file("invalid-tinygltf-BoundsChecking/") + f); }, f);
  }
}

// --- ambient -------------------------------------------------------------------------------

// No lights in the file: the default rig's sky and ground come with its directional lights.
TEST(GeneratedGltf, WithoutLightsTheSceneGetsTheDefaultAmbient) {
  const LoadResult r = loadText(quad().gltfText());
  const AmbientLight expect = defaultAmbientLight();
  ASSERT_FALSE(expect.isZero());
  EXPECT_EQ(r.scene.ambient.sky_irradiance, expect.sky_irradiance);
  EXPECT_EQ(r.scene.ambient.ground_irradiance, expect.ground_irradiance);
  EXPECT_EQ(r.scene.ambient.up, expect.up);
}

// A file that brings its own lights (scene extras skin_lights) gets no ambient on top.
TEST(GeneratedGltf, WithItsOwnLightsTheSceneKeepsAZeroAmbient) {
  GltfFile f = quad();
  f.doc["scenes"][0]["extras"]["skin_lights"] = {
      {{"direction", {0.0, 0.6, 0.8}}, {"intensity", 2.0}, {"casts_shadow", true}}};
  const LoadResult r = loadText(f.gltfText());
  ASSERT_EQ(r.scene.lights.size(), 1u);
  EXPECT_FLOAT_EQ(r.scene.lights[0].intensity, 2.0f);
  EXPECT_TRUE(r.scene.ambient.isZero());
}

// Scene extras skin_ambient (what gltf_writer writes for a scene with an ambient) is read back,
// with up normalised, and wins over the default; bad values are refused in one line.
TEST(GeneratedGltf, ItsOwnAmbientIsReadAndCheckedAndWinsOverTheDefault) {
  GltfFile f = quad();
  f.doc["scenes"][0]["extras"]["skin_ambient"] = {
      {"sky", {0.5, 0.25, 0.125}}, {"ground", {0.0, 0.1, 0.2}}, {"up", {0.0, 0.0, 2.0}}};
  const LoadResult r = loadText(f.gltfText());
  EXPECT_EQ(r.scene.ambient.sky_irradiance, glm::vec3(0.5f, 0.25f, 0.125f));
  EXPECT_EQ(r.scene.ambient.ground_irradiance, glm::vec3(0.0f, 0.1f, 0.2f));
  EXPECT_EQ(r.scene.ambient.up, glm::vec3(0.0f, 0.0f, 1.0f));
  for (const char* bad : {R"({"sky": [-1, 0, 0]})", R"({"up": [0, 0, 0]})", R"({"ground": [1, 2]})",
                          R"([1, 2, 3])"}) {
    GltfFile g = quad();
    g.doc["scenes"][0]["extras"]["skin_ambient"] = nlohmann::json::parse(bad);
    EXPECT_MESSAGE([&] { loadText(g.gltfText()); }, "skin_ambient");
  }
}

}  // namespace
}  // namespace skin
