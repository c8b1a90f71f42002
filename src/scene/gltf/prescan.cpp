#include "scene/gltf/prescan.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "scene/gltf/asset_paths.hpp"
#include "scene/gltf/file_io.hpp"

namespace skin::gltf {

namespace {

// Required extensions whose meaning the loader implements: quantized attributes are read
// like any other normalized/integer accessor; diffuse transmission only feeds the
// kernel-size map.
const std::set<std::string> kSupportedRequiredExtensions = {"KHR_mesh_quantization",
                                                            "KHR_materials_diffuse_transmission"};

std::uint32_t readU32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

void checkRequiredExtensions(const LoadContext& ctx, const json& doc) {
  const auto it = doc.find("extensionsRequired");
  if (it == doc.end()) return;
  if (!it->is_array()) ctx.fail("extensionsRequired is not an array");
  for (const json& ext : *it) {
    if (!ext.is_string()) ctx.fail("extensionsRequired holds a non-string entry");
    const std::string name = ext.get<std::string>();
    if (!kSupportedRequiredExtensions.count(name)) {
      ctx.fail("requires extension " + name + " (extensionsRequired), which this loader does not " +
               "support");
    }
  }
}

// Sizes the file declares, checked before tinygltf or we allocate by them.
void checkDeclaredSizes(const LoadContext& ctx, const Input& in) {
  const json& doc = in.doc;
  if (const auto acc = doc.find("accessors"); acc != doc.end() && acc->is_array()) {
    for (std::size_t i = 0; i < acc->size(); ++i) {
      const json& a = (*acc)[i];
      if (!a.is_object()) continue;
      const auto count = a.find("count");
      if (count != a.end() && count->is_number() &&
          count->get<double>() > static_cast<double>(ctx.options.max_accessor_count)) {
        ctx.fail("accessor " + std::to_string(i) + ": count " + count->dump() +
                 " is over the limit of " + std::to_string(ctx.options.max_accessor_count));
      }
    }
  }
  if (const auto bufs = doc.find("buffers"); bufs != doc.end() && bufs->is_array()) {
    for (std::size_t i = 0; i < bufs->size(); ++i) {
      const json& b = (*bufs)[i];
      if (!b.is_object()) continue;
      const auto len = b.find("byteLength");
      if (len == b.end() || !len->is_number()) continue;  // tinygltf names that error
      const double declared = len->get<double>();
      const auto uri = b.find("uri");
      const bool has_uri = uri != b.end() && uri->is_string();
      const std::string where = "buffer " + std::to_string(i) + ": byteLength " + len->dump();
      if (!has_uri && in.is_glb) {
        if (declared > static_cast<double>(in.bin_size)) {
          ctx.fail(where + " is larger than the GLB BIN chunk (" + std::to_string(in.bin_size) +
                   " bytes)");
        }
      } else if (has_uri && uri->get_ref<const std::string&>().rfind("data:", 0) == 0) {
        if (declared > static_cast<double>(uri->get_ref<const std::string&>().size())) {
          ctx.fail(where + " is larger than its data: URI can hold");
        }
      } else if (declared > static_cast<double>(ctx.options.max_file_bytes)) {
        ctx.fail(where + " is over the limit of " + std::to_string(ctx.options.max_file_bytes));
      }
    }
  }
}

// tinygltf 2.7 hands an image's buffer view to the decoder without checking it lies in
// its buffer (found by fuzz/): check before it reads out of bounds.
void checkImageViews(const LoadContext& ctx, const json& doc) {
  const auto images = doc.find("images");
  if (images == doc.end() || !images->is_array()) return;
  const auto number = [](const json* j, const char* key, double fallback) {
    if (!j || !j->is_object()) return -1.0;
    const auto it = j->find(key);
    if (it == j->end()) return fallback;
    return it->is_number() ? it->get<double>() : -1.0;
  };
  const auto entry = [&](const char* array, double index) -> const json* {
    const auto a = doc.find(array);
    if (a == doc.end() || !a->is_array() || index < 0 || index >= static_cast<double>(a->size())) {
      return nullptr;
    }
    return &(*a)[static_cast<std::size_t>(index)];
  };
  for (std::size_t i = 0; i < images->size(); ++i) {
    const json* image = &(*images)[i];
    if (!image->is_object() || !image->contains("bufferView")) continue;
    const std::string where = "image " + std::to_string(i);
    const double view_index = number(image, "bufferView", -1);
    const json* view = entry("bufferViews", view_index);
    if (!view)
      ctx.fail(where + ": buffer view " + (*image)["bufferView"].dump() + " does not exist");
    const double buffer_index = number(view, "buffer", -1);
    const json* buffer = entry("buffers", buffer_index);
    if (!buffer) ctx.fail(where + ": buffer view refers to a buffer that does not exist");
    const double offset = number(view, "byteOffset", 0), length = number(view, "byteLength", -1);
    const double size = number(buffer, "byteLength", -1);
    if (offset < 0 || length < 0 || size < 0 || offset + length > size) {
      ctx.fail(where + ": buffer view " + (*image)["bufferView"].dump() + " lies outside buffer " +
               std::to_string(static_cast<long long>(buffer_index)));
    }
  }
}

// Buffer and image URIs, before tinygltf reads anything they name (see "Files outside the
// model's folder" in gltf_loader.hpp).
void checkUris(const LoadContext& ctx, const json& doc, const std::string& base_dir) {
  const std::vector<std::string> allowed = allowedFolders(base_dir, ctx.options.asset_roots);
  for (const std::string key : {"buffers", "images"}) {
    const auto list = doc.find(key);
    if (list == doc.end() || !list->is_array()) continue;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const json* uri = member(&(*list)[i], "uri");
      if (!uri || !uri->is_string()) continue;
      const std::string& text = uri->get_ref<const std::string&>();
      const std::string shown = text.size() > 80 ? text.substr(0, 80) + "..." : text;
      const std::string where =
          (key == "buffers" ? "buffer " : "image ") + std::to_string(i) + ": URI '" + shown + "' ";
      std::string why;
      if (text.rfind("data:", 0) == 0) {
        if (!dataUriDecodes(text, &why)) ctx.fail(where + why);
        continue;
      }
      if (!resolveRelativeUri(text, base_dir, allowed, &why)) ctx.fail(where + why);
    }
  }
}

}  // namespace

int jsonDepth(const char* text, std::size_t size) {
  int depth = 0, max_depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      max_depth = std::max(max_depth, ++depth);
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return max_depth;
}

Input prescan(const LoadContext& ctx, const std::uint8_t* data, std::size_t size,
              const std::string& base_dir, MemoryLedger& ledger) {
  Input in;
  if (size == 0) ctx.fail("file is empty");
  if (size > ctx.options.max_file_bytes) {
    ctx.fail("file is " + std::to_string(size) + " bytes, over the limit of " +
             std::to_string(ctx.options.max_file_bytes));
  }
  ledger.charge("the file itself (" + std::to_string(size) + " bytes)", size);
  if (size >= 4 && std::memcmp(data, "glTF", 4) == 0) {
    in.is_glb = true;
    if (size < 20) {
      ctx.fail("truncated GLB: the header and first chunk header need 20 bytes, the file has " +
               std::to_string(size));
    }
    const std::uint32_t version = readU32(data + 4);
    if (version != 2) ctx.fail("GLB container version " + std::to_string(version) + ", expected 2");
    const std::uint32_t length = readU32(data + 8);
    if (length > size) {
      ctx.fail("truncated GLB: its header says " + std::to_string(length) +
               " bytes, the file has " + std::to_string(size));
    }
    if (length < 20) ctx.fail("GLB header length " + std::to_string(length) + " is too small");
    const std::uint32_t json_len = readU32(data + 12);
    if (readU32(data + 16) != 0x4E4F534Au) ctx.fail("the first GLB chunk is not a JSON chunk");
    if (json_len > length - 20) {
      ctx.fail("GLB JSON chunk of " + std::to_string(json_len) +
               " bytes runs past the end of the file");
    }
    in.json_text = reinterpret_cast<const char*>(data + 20);
    in.json_size = json_len;
    // In 64 bits: json_len + 3 wraps a 32-bit size_t when json_len is near 4 GiB.
    const std::uint64_t bin_at =
        20 + ((static_cast<std::uint64_t>(json_len) + 3) & ~std::uint64_t{3});
    if (bin_at + 8 <= length && readU32(data + bin_at + 4) == 0x004E4942u) {
      const std::uint32_t bin_len = readU32(data + bin_at);
      if (bin_len > length - bin_at - 8) {
        ctx.fail("GLB BIN chunk of " + std::to_string(bin_len) +
                 " bytes runs past the end of the file");
      }
      in.bin_size = bin_len;
    }
  } else {
    std::size_t i = 0;
    while (i < size && std::isspace(data[i])) ++i;
    if (i == size || data[i] != '{') {
      ctx.fail("not a glTF file: no GLB magic 'glTF' and the text is not a JSON object");
    }
    in.json_text = reinterpret_cast<const char*>(data);
    in.json_size = size;
  }
  if (jsonDepth(in.json_text, in.json_size) > kMaxJsonDepth) {
    ctx.fail("JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  }
  ledger.charge("the JSON (" + std::to_string(in.json_size) + " bytes) as parsed trees",
                parsedJsonBytes(jsonTextShape(in.json_text, in.json_size)));
  try {
    in.doc = json::parse(in.json_text, in.json_text + in.json_size);
  } catch (const json::exception& e) {
    std::string what = e.what();
    const auto bracket = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
      what = what.substr(bracket + 2);
    }
    ctx.fail("JSON error: " + oneLine(what));
  }
  if (!in.doc.is_object()) ctx.fail("JSON error: the top level is not an object");
  checkRequiredExtensions(ctx, in.doc);
  checkDeclaredSizes(ctx, in);
  checkImageViews(ctx, in.doc);
  checkUris(ctx, in.doc, base_dir);
  in.demand = chargeScene(ctx, in.doc, ledger);
  return in;
}

}  // namespace skin::gltf
