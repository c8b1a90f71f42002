// Writes the fuzzer's seed corpus: small valid scenes (written by gltf_writer, as .glb and
// as .gltf with a base64 buffer) and broken variants of them, one per kind of bad input
// the loader refuses. Only files this project generates; no third-party data.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "scene/gltf_writer.hpp"

namespace {

using json = nlohmann::json;
using Bytes = std::vector<std::uint8_t>;

std::string g_dir;

void save(const std::string& name, const Bytes& bytes) {
  std::ofstream(g_dir + "/" + name, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}
void save(const std::string& name, const std::string& text) {
  save(name, Bytes(text.begin(), text.end()));
}

std::uint32_t u32(const Bytes& b, std::size_t at) {
  return b[at] | (b[at + 1] << 8) | (b[at + 2] << 16) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24);
}

std::string base64(const Bytes& in) {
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

// GLB → (JSON, BIN).
void split(const Bytes& glb, json* doc, Bytes* bin) {
  const std::uint32_t json_len = u32(glb, 12);
  *doc = json::parse(glb.begin() + 20, glb.begin() + 20 + json_len);
  const std::size_t at = 20 + json_len;
  bin->assign(glb.begin() + at + 8, glb.begin() + at + 8 + u32(glb, at));
}

Bytes joinGlb(const json& doc, const Bytes& bin) {
  std::string text = doc.dump();
  while (text.size() % 4) text += ' ';
  Bytes b = bin;
  while (b.size() % 4) b.push_back(0);
  Bytes out = {'g', 'l', 'T', 'F'};
  const auto put = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  put(2);
  put(static_cast<std::uint32_t>(28 + text.size() + b.size()));
  put(static_cast<std::uint32_t>(text.size()));
  put(0x4E4F534Au);
  out.insert(out.end(), text.begin(), text.end());
  put(static_cast<std::uint32_t>(b.size()));
  put(0x004E4942u);
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

std::string asGltf(json doc, const Bytes& bin) {
  doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bin);
  return doc.dump();
}

skin::Scene sphereScene(int rings, int segs, bool images) {
  skin::Scene s;
  skin::SceneObject o;
  skin::Mesh& m = o.mesh.edit();
  for (int r = 0; r <= rings; ++r) {
    for (int k = 0; k <= segs; ++k) {
      const float th = 3.14159265f * r / rings, ph = 6.2831853f * k / segs;
      const glm::vec3 p(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m.positions.push_back(0.1f * p);
      m.normals.push_back(p);
      m.uv0.push_back({static_cast<float>(k) / segs, static_cast<float>(r) / rings});
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int k = 0; k < segs; ++k) {
      const std::uint32_t a = r * (segs + 1) + k, b = a + segs + 1;
      m.indices.insert(m.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
    }
  }
  if (images) {
    o.material.base_color = skin::Image{2, 2, 4, Bytes(16, 180)};
    o.material.normal_map = skin::Image{1, 1, 3, {128, 128, 255}};
    o.material.kernel_size_map = skin::Image{1, 1, 1, {100}};
  }
  o.model = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0.1f, 0));
  s.objects.push_back(o);
  skin::SceneObject hair = o;
  hair.role = skin::MeshRole::kHair;
  if (images) s.objects.push_back(hair);
  s.lights.push_back({});
  s.camera_from_file = images;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  g_dir = argv[1];
  const Bytes small = skin::encodeGlb(sphereScene(3, 4, false));
  const Bytes textured = skin::encodeGlb(sphereScene(2, 3, true));
  save("valid_small.glb", small);
  save("valid_textured.glb", textured);
  json doc;
  Bytes bin;
  split(small, &doc, &bin);
  save("valid_small.gltf", asGltf(doc, bin));

  // Variants of the small scene, each broken in one way.
  const auto variant = [&](const std::string& name, auto&& edit) {
    json d = doc;
    Bytes b = bin;
    edit(d, b);
    save(name + ".glb", joinGlb(d, b));
    save(name + ".gltf", asGltf(d, b));
  };
  variant("u8_indices_nonindexed",
          [](json& d, Bytes&) { d["meshes"][0]["primitives"][0].erase("indices"); });
  variant("draco_required",
          [](json& d, Bytes&) { d["extensionsRequired"] = {"KHR_draco_mesh_compression"}; });
  variant("count_past_view", [](json& d, Bytes&) { d["accessors"][0]["count"] = 1000; });
  variant("count_huge", [](json& d, Bytes&) { d["accessors"][0]["count"] = 4000000000.0; });
  variant("view_past_buffer", [](json& d, Bytes&) { d["bufferViews"][0]["byteLength"] = 1 << 20; });
  variant("stride_bad", [](json& d, Bytes&) { d["bufferViews"][0]["byteStride"] = 2; });
  variant("nan_position", [](json& d, Bytes& b) {
    const std::size_t at = d["bufferViews"][0].value("byteOffset", std::size_t{0});
    b[at + 2] = 0xC0;
    b[at + 3] = 0x7F;
  });
  variant("index_out_of_range", [](json& d, Bytes& b) {
    const int view =
        d["accessors"][d["meshes"][0]["primitives"][0]["indices"].get<int>()]["bufferView"];
    const std::size_t at = d["bufferViews"][view].value("byteOffset", std::size_t{0});
    b[at + 3] = 0x7F;
  });
  variant("sparse_position", [](json& d, Bytes& b) {
    const std::size_t at = b.size();
    b.insert(b.end(), {1, 0, 0, 0});  // index 1 (u32)
    const float v[3] = {0.05f, 0.05f, 0.05f};
    b.insert(b.end(), reinterpret_cast<const std::uint8_t*>(v),
             reinterpret_cast<const std::uint8_t*>(v) + 12);
    d["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 4}});
    d["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at + 4}, {"byteLength", 12}});
    const int n = static_cast<int>(d["bufferViews"].size());
    d["accessors"][0]["sparse"] = {{"count", 1},
                                   {"indices", {{"bufferView", n - 2}, {"componentType", 5125}}},
                                   {"values", {{"bufferView", n - 1}}}};
    d["buffers"][0]["byteLength"] = b.size();
  });
  variant("lines_mode", [](json& d, Bytes&) { d["meshes"][0]["primitives"][0]["mode"] = 1; });
  variant("node_cycle", [](json& d, Bytes&) { d["nodes"][0]["children"] = {0}; });
  variant("no_uv", [](json& d, Bytes&) {
    d["meshes"][0]["primitives"][0]["attributes"].erase("TEXCOORD_0");
  });
  variant("opaque_no_uv", [](json& d, Bytes&) {
    d["meshes"][0]["primitives"][0]["attributes"].erase("TEXCOORD_0");
    d["meshes"][0]["extras"] = {{"skin_role", "opaque"}};
  });
  variant("centimetres", [](json& d, Bytes&) { d["nodes"][0]["scale"] = {100, 100, 100}; });
  // Issue 15's memory bombs, for the fuzzer to grow from: the budget must meet each.
  variant("zero_filled_accessors", [](json& d, Bytes&) {
    d["accessors"].push_back({{"componentType", 5126}, {"type", "VEC3"}, {"count", 149999999}});
    d["accessors"].push_back({{"componentType", 5126}, {"type", "VEC2"}, {"count", 149999999}});
    const int n = static_cast<int>(d["accessors"].size());
    d["meshes"][0]["primitives"][0] = {
        {"attributes", {{"POSITION", n - 2}, {"NORMAL", n - 2}, {"TEXCOORD_0", n - 1}}}};
  });
  variant("zero_filled_small", [](json& d, Bytes&) {
    d["accessors"].push_back({{"componentType", 5126}, {"type", "VEC3"}, {"count", 300000}});
    d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] =
        static_cast<int>(d["accessors"].size() - 1);
  });
  variant("instances", [](json& d, Bytes&) {
    d["scenes"][0]["nodes"] = json::array();
    for (int i = 0; i < 2000; ++i) {
      d["nodes"].push_back({{"mesh", 0}});
      d["scenes"][0]["nodes"].push_back(d["nodes"].size() - 1);
    }
  });
  // The shape of the fuzzer's first slow input: many nodes placing one mesh whose UVs are
  // outside [0,1], so each object would be remapped and overlap-checked were it not shared.
  variant("instances_tiled_uvs", [](json& d, Bytes& b) {
    const int uv = d["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"].get<int>();
    const int view = d["accessors"][uv]["bufferView"].get<int>();
    const std::size_t at = d["bufferViews"][view].value("byteOffset", std::size_t{0});
    const std::size_t floats = d["accessors"][uv]["count"].get<std::size_t>() * 2;
    for (std::size_t i = 0; i < floats; ++i) {
      float v = 0.0f;
      std::memcpy(&v, &b[at + 4 * i], 4);
      v = 3.0f * v - 1.0f;  // [0,1] → [-1,2]: tiled
      std::memcpy(&b[at + 4 * i], &v, 4);
    }
    d["accessors"][uv].erase("min");
    d["accessors"][uv].erase("max");
    d["scenes"][0]["nodes"] = json::array();
    for (int i = 0; i < 2000; ++i) {
      d["nodes"].push_back({{"mesh", 0}});
      d["scenes"][0]["nodes"].push_back(d["nodes"].size() - 1);
    }
  });
  variant("node_dag", [](json& d, Bytes&) {
    const int first = static_cast<int>(d["nodes"].size());
    for (int i = 0; i < 30; ++i)
      d["nodes"].push_back({{"children", {first + i + 1, first + i + 1}}});
    d["nodes"].push_back({{"mesh", 0}});
    d["scenes"][0]["nodes"] = {first};
  });
  variant("deep_nodes", [](json& d, Bytes&) {
    const int first = static_cast<int>(d["nodes"].size());
    for (int i = 0; i < 100; ++i) d["nodes"].push_back({{"children", {first + i + 1}}});
    d["nodes"].push_back({{"mesh", 0}});
    d["scenes"][0]["nodes"] = {first};
  });
  variant("dotdot_image_uri", [](json& d, Bytes&) {
    if (d.contains("images") && !d["images"].empty()) {
      d["images"][0] = {{"uri", "../../../../etc/hostname"}};
    } else {
      d["images"] = {{{"uri", "%2e%2e/%2e%2e/etc/hostname"}}};
    }
  });
  variant("dotdot_buffer_uri", [](json& d, Bytes&) {
    d["buffers"].push_back({{"byteLength", 16}, {"uri", "../../../../proc/self/environ"}});
  });
  variant("file_uri", [](json& d, Bytes&) {
    d["buffers"].push_back({{"byteLength", 16}, {"uri", "file:///etc/hostname"}});
  });
  variant("bad_data_uri", [](json& d, Bytes&) {
    d["buffers"].push_back(
        {{"byteLength", 3}, {"uri", "data:application/octet-stream;base64,@@@@"}});
  });
  // A 1×1 PNG and a SOF-only JPEG whose headers claim 16384² pixels, used by a material.
  const auto huge_image = [&](const char* name, const Bytes& image, const char* mime) {
    variant(name, [image, mime](json& d, Bytes& b) {
      while (b.size() % 4) b.push_back(0);
      const std::size_t at = b.size();
      b.insert(b.end(), image.begin(), image.end());
      d["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", image.size()}});
      d["buffers"][0]["byteLength"] = b.size();
      d["images"] = {{{"bufferView", d["bufferViews"].size() - 1}, {"mimeType", mime}}};
      d["textures"] = {{{"source", 0}}};
      d["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
      d["meshes"][0]["primitives"][0]["material"] = 0;
    });
  };
  Bytes png = {0x89, 'P', 'N', 'G',  '\r', '\n', 0x1A, '\n', 0,   0,   0,   13,   'I',  'H',  'D',
               'R',  0,   0,   0x40, 0,    0,    0,    0x40, 0,   8,   6,   0,    0,    0,    0,
               0,    0,   0,   0,    0,    0,    0,    'I',  'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  huge_image("huge_png_header", png, "image/png");
  huge_image("huge_jpeg_header",
             Bytes{0xFF, 0xD8, 0xFF, 0xC0, 0x00, 0x11, 0x08, 0x40, 0x00, 0x40, 0x00,
                   0x03, 0x01, 0x11, 0x00, 0x02, 0x11, 0x00, 0x03, 0x11, 0x00},
             "image/jpeg");

  Bytes truncated(textured.begin(), textured.begin() + textured.size() / 2);
  save("truncated.glb", truncated);
  Bytes magic = small;
  magic[0] = 'x';
  save("bad_magic.glb", magic);
  save("json_error.gltf", std::string("{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [}"));
  save("deep.gltf", "{\"a\":" + std::string(200, '[') + std::string(200, ']') + "}");
  save("empty.gltf", std::string());
  return 0;
}
