#include "scene/gltf_loader.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <tiny_gltf.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "scene/default_head.hpp"
#include "scene/mesh_tools.hpp"

// stb_image with internal linkage: tinygltf's shared library does not export its copy, and a
// private one cannot collide with another library's.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO
#define STBI_ONLY_PNG  // the two formats glTF 2.0 allows
#define STBI_ONLY_JPEG
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace skin {

std::string toString(MeshRole role) {
  switch (role) {
    case MeshRole::kSkin:
      return "skin";
    case MeshRole::kHair:
      return "hair";
    case MeshRole::kOpaque:
      return "opaque";
  }
  return "?";
}

namespace {

using json = nlohmann::json;

constexpr int kMaxJsonDepth = 64;
constexpr int kMaxNodeDepth = 64;
constexpr std::size_t kMaxNodeVisits = 100000;

// Required extensions whose meaning the loader implements: quantized attributes are read
// like any other normalized/integer accessor; diffuse transmission only feeds the
// kernel-size map.
const std::set<std::string> kSupportedRequiredExtensions = {"KHR_mesh_quantization",
                                                            "KHR_materials_diffuse_transmission"};

std::string oneLine(const std::string& text) {
  std::string out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) continue;
    if (!out.empty()) out += "; ";
    out += line;
  }
  return out;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

std::string dirName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string stemOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

bool isFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Reads a whole file, refusing sizes over `max_bytes` before allocating.
bool readFileCapped(const std::string& path, std::size_t max_bytes, std::vector<std::uint8_t>* out,
                    std::string* why) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    *why = std::strerror(errno);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    *why = "not a regular file";
    return false;
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    *why = "file is " + std::to_string(st.st_size) + " bytes, over the limit of " +
           std::to_string(max_bytes);
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *why = std::strerror(errno);
    return false;
  }
  out->resize(static_cast<std::size_t>(st.st_size));
  if (!out->empty()) in.read(reinterpret_cast<char*>(out->data()), st.st_size);
  if (!in) {
    *why = "read failed";
    return false;
  }
  return true;
}

// --- tinygltf callbacks ---------------------------------------------------------------------

struct CallbackContext {
  bool allow_external_files = true;
  std::size_t max_file_bytes = 0;
  std::size_t max_image_pixels = 0;
};

bool fsFileExists(const std::string& path, void* user) {
  const auto* ctx = static_cast<const CallbackContext*>(user);
  return ctx->allow_external_files && isFile(path);
}

// tinygltf's default expands paths with wordexp(); a URI is a path, not a shell word.
std::string fsExpandFilePath(const std::string& path, void*) {
  return path;
}

bool fsReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
  const auto* ctx = static_cast<const CallbackContext*>(user);
  std::string why = "external files are disabled for this load";
  if (ctx->allow_external_files && readFileCapped(path, ctx->max_file_bytes, out, &why)) {
    return true;
  }
  if (err) *err += "cannot read '" + path + "' (" + why + ")\n";
  return false;
}

bool fsWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                      void*) {
  if (err) *err += "the loader does not write files\n";
  return false;
}

// stb grows its PNG data buffer to each chunk's declared length before reading it, so a
// 100-byte PNG can make it allocate gigabytes: check that every chunk fits the data first.
bool pngChunksFit(const unsigned char* bytes, std::size_t size) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size < 8 || std::memcmp(bytes, kSignature, 8) != 0) return true;  // not a PNG
  std::size_t at = 8;
  while (at + 12 <= size) {
    const std::size_t length = (static_cast<std::size_t>(bytes[at]) << 24) |
                               (static_cast<std::size_t>(bytes[at + 1]) << 16) |
                               (static_cast<std::size_t>(bytes[at + 2]) << 8) | bytes[at + 3];
    if (length > size - at - 12) return false;
    if (std::memcmp(bytes + at + 4, "IEND", 4) == 0) return true;
    at += 12 + length;
  }
  return true;  // a missing IEND is stb's to report
}

// Decodes with stb but checks the header first, so a PNG that claims 100000×100000 pixels
// is refused instead of allocated. Keeps the file's channel count and 8 bits per channel.
bool decodeImage(tinygltf::Image* image, const int image_idx, std::string* err, std::string*, int,
                 int, const unsigned char* bytes, int size, void* user) {
  const auto* ctx = static_cast<const CallbackContext*>(user);
  int w = 0, h = 0, comp = 0;
  if (size <= 0 || !pngChunksFit(bytes, static_cast<std::size_t>(size))) {
    if (err) *err += "image " + std::to_string(image_idx) + ": truncated or corrupt PNG\n";
    return false;
  }
  if (!stbi_info_from_memory(bytes, size, &w, &h, &comp)) {
    if (err) {
      *err += "image " + std::to_string(image_idx) + ": cannot decode (" + stbi_failure_reason() +
              ")\n";
    }
    return false;
  }
  if (w <= 0 || h <= 0 ||
      static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) > ctx->max_image_pixels) {
    if (err) {
      *err += "image " + std::to_string(image_idx) + ": " + std::to_string(w) + "x" +
              std::to_string(h) + " is over the limit of " + std::to_string(ctx->max_image_pixels) +
              " pixels\n";
    }
    return false;
  }
  unsigned char* pixels = stbi_load_from_memory(bytes, size, &w, &h, &comp, 0);
  if (!pixels) {
    if (err) {
      *err += "image " + std::to_string(image_idx) + ": cannot decode (" + stbi_failure_reason() +
              ")\n";
    }
    return false;
  }
  image->width = w;
  image->height = h;
  image->component = comp;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image.assign(pixels, pixels + static_cast<std::size_t>(w) * h * comp);
  stbi_image_free(pixels);
  return true;
}

// --- JSON pre-scan ----------------------------------------------------------------------------

std::uint32_t readU32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

// tinygltf converts JSON into its Value tree recursively; a deep document would overflow the
// stack there, so the depth is checked on the raw text first.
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

struct Input {
  bool is_glb = false;
  const char* json_text = nullptr;
  std::size_t json_size = 0;
  std::size_t bin_size = 0;  // GLB BIN chunk, 0 when absent
  json doc;
};

// --- the loader ------------------------------------------------------------------------------

struct SidecarEntry {
  std::optional<MeshRole> role;
  std::optional<std::string> base_color, normal, specular, kernel_size, occlusion;
  std::optional<float> normal_scale, roughness, specular_intensity;
  bool flip_y = false;  // the entry's images keep v = 0 in their bottom row
};

struct Sidecar {
  std::string path;
  std::map<std::string, SidecarEntry> meshes, materials;
};

struct PrimitiveMesh {
  Mesh mesh;
  int material = -1;
  int mesh_index = 0;
  int primitive_index = 0;
  int uv_accessor[2] = {-1, -1};
  bool had_normals = false;
};

struct Instance {
  int mesh = -1;
  glm::mat4 world{1.0f};
};

class GltfLoader {
 public:
  GltfLoader(std::string file, std::string base_dir, const LoadOptions& options)
      : file_(std::move(file)), base_dir_(std::move(base_dir)), options_(options) {}

  LoadResult load(const std::uint8_t* data, std::size_t size) {
    Input input = prescan(data, size);
    parseWithTinygltf(data, size, input);
    doc_ = std::move(input.doc);
    LoadResult result;
    result.scene = buildScene();
    result.warnings = std::move(warnings_);
    return result;
  }

  void setSidecar(Sidecar sidecar) { sidecar_ = std::move(sidecar); }
  void addWarning(const std::string& line) { warnings_.push_back(line); }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_ + ": " + what); }
  void warn(const std::string& what) { warnings_.push_back(file_ + ": " + what); }

  Input prescan(const std::uint8_t* data, std::size_t size) {
    Input in;
    if (size == 0) fail("file is empty");
    if (size > options_.max_file_bytes) {
      fail("file is " + std::to_string(size) + " bytes, over the limit of " +
           std::to_string(options_.max_file_bytes));
    }
    if (size >= 4 && std::memcmp(data, "glTF", 4) == 0) {
      in.is_glb = true;
      if (size < 20) {
        fail("truncated GLB: the header and first chunk header need 20 bytes, the file has " +
             std::to_string(size));
      }
      const std::uint32_t version = readU32(data + 4);
      if (version != 2) fail("GLB container version " + std::to_string(version) + ", expected 2");
      const std::uint32_t length = readU32(data + 8);
      if (length > size) {
        fail("truncated GLB: its header says " + std::to_string(length) + " bytes, the file has " +
             std::to_string(size));
      }
      if (length < 20) fail("GLB header length " + std::to_string(length) + " is too small");
      const std::uint32_t json_len = readU32(data + 12);
      if (readU32(data + 16) != 0x4E4F534Au) fail("the first GLB chunk is not a JSON chunk");
      if (json_len > length - 20) {
        fail("GLB JSON chunk of " + std::to_string(json_len) +
             " bytes runs past the end of the file");
      }
      in.json_text = reinterpret_cast<const char*>(data + 20);
      in.json_size = json_len;
      const std::size_t bin_at = 20 + ((static_cast<std::size_t>(json_len) + 3) & ~std::size_t{3});
      if (bin_at + 8 <= length && readU32(data + bin_at + 4) == 0x004E4942u) {
        const std::uint32_t bin_len = readU32(data + bin_at);
        if (bin_len > length - bin_at - 8) {
          fail("GLB BIN chunk of " + std::to_string(bin_len) +
               " bytes runs past the end of the file");
        }
        in.bin_size = bin_len;
      }
    } else {
      std::size_t i = 0;
      while (i < size && std::isspace(data[i])) ++i;
      if (i == size || data[i] != '{') {
        fail("not a glTF file: no GLB magic 'glTF' and the text is not a JSON object");
      }
      in.json_text = reinterpret_cast<const char*>(data);
      in.json_size = size;
    }
    if (jsonDepth(in.json_text, in.json_size) > kMaxJsonDepth) {
      fail("JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    try {
      in.doc = json::parse(in.json_text, in.json_text + in.json_size);
    } catch (const json::exception& e) {
      std::string what = e.what();
      const auto bracket = what.find("] ");
      if (what.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
        what = what.substr(bracket + 2);
      }
      fail("JSON error: " + oneLine(what));
    }
    if (!in.doc.is_object()) fail("JSON error: the top level is not an object");
    checkRequiredExtensions(in.doc);
    checkDeclaredSizes(in);
    checkImageViews(in.doc);
    return in;
  }

  void checkRequiredExtensions(const json& doc) const {
    const auto it = doc.find("extensionsRequired");
    if (it == doc.end()) return;
    if (!it->is_array()) fail("extensionsRequired is not an array");
    for (const json& ext : *it) {
      if (!ext.is_string()) fail("extensionsRequired holds a non-string entry");
      const std::string name = ext.get<std::string>();
      if (!kSupportedRequiredExtensions.count(name)) {
        fail("requires extension " + name + " (extensionsRequired), which this loader does not " +
             "support");
      }
    }
  }

  // Sizes the file declares, checked before tinygltf or we allocate by them.
  void checkDeclaredSizes(const Input& in) const {
    const json& doc = in.doc;
    if (const auto acc = doc.find("accessors"); acc != doc.end() && acc->is_array()) {
      for (std::size_t i = 0; i < acc->size(); ++i) {
        const json& a = (*acc)[i];
        if (!a.is_object()) continue;
        const auto count = a.find("count");
        if (count != a.end() && count->is_number() &&
            count->get<double>() > static_cast<double>(options_.max_accessor_count)) {
          fail("accessor " + std::to_string(i) + ": count " + count->dump() +
               " is over the limit of " + std::to_string(options_.max_accessor_count));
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
            fail(where + " is larger than the GLB BIN chunk (" + std::to_string(in.bin_size) +
                 " bytes)");
          }
        } else if (has_uri && uri->get_ref<const std::string&>().rfind("data:", 0) == 0) {
          if (declared > static_cast<double>(uri->get_ref<const std::string&>().size())) {
            fail(where + " is larger than its data: URI can hold");
          }
        } else if (declared > static_cast<double>(options_.max_file_bytes)) {
          fail(where + " is over the limit of " + std::to_string(options_.max_file_bytes));
        }
      }
    }
  }

  // tinygltf 2.7 hands an image's buffer view to the decoder without checking it lies in
  // its buffer (found by fuzz/): check before it reads out of bounds.
  void checkImageViews(const json& doc) const {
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
      if (a == doc.end() || !a->is_array() || index < 0 ||
          index >= static_cast<double>(a->size())) {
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
      if (!view) fail(where + ": buffer view " + (*image)["bufferView"].dump() + " does not exist");
      const double buffer_index = number(view, "buffer", -1);
      const json* buffer = entry("buffers", buffer_index);
      if (!buffer) fail(where + ": buffer view refers to a buffer that does not exist");
      const double offset = number(view, "byteOffset", 0), length = number(view, "byteLength", -1);
      const double size = number(buffer, "byteLength", -1);
      if (offset < 0 || length < 0 || size < 0 || offset + length > size) {
        fail(where + ": buffer view " + (*image)["bufferView"].dump() + " lies outside buffer " +
             std::to_string(static_cast<long long>(buffer_index)));
      }
    }
  }

  void parseWithTinygltf(const std::uint8_t* data, std::size_t size, const Input& in) {
    callbacks_.allow_external_files = options_.allow_external_files;
    callbacks_.max_file_bytes = options_.max_file_bytes;
    callbacks_.max_image_pixels = options_.max_image_pixels;
    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(&decodeImage, &callbacks_);
    tinygltf::FsCallbacks fs{&fsFileExists, &fsExpandFilePath, &fsReadWholeFile, &fsWriteWholeFile,
                             &callbacks_};
    gltf.SetFsCallbacks(fs);
    std::string err, warn_text;
    const bool ok = in.is_glb
                        ? gltf.LoadBinaryFromMemory(&model_, &err, &warn_text, data,
                                                    static_cast<unsigned int>(size), base_dir_)
                        : gltf.LoadASCIIFromString(&model_, &err, &warn_text,
                                                   reinterpret_cast<const char*>(data),
                                                   static_cast<unsigned int>(size), base_dir_);
    for (const std::string& line : splitLines(warn_text)) warn_lines_.push_back(line);
    if (!ok) fail(err.empty() ? "tinygltf could not load it" : oneLine(err));
    for (const std::string& line : warn_lines_) warn(line);
  }

  // --- accessors ---------------------------------------------------------------------------

  static double readComponent(const std::uint8_t* p, int type, bool normalized) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        std::int8_t v;
        std::memcpy(&v, p, 1);
        return normalized ? std::max(v / 127.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        std::uint8_t v;
        std::memcpy(&v, p, 1);
        return normalized ? v / 255.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        std::int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return normalized ? v / 4294967295.0 : v;
      }
      default: {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
    }
  }

  static int componentSize(int type) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return 1;
      case TINYGLTF_COMPONENT_TYPE_SHORT:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return 2;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return 4;
      default:
        return 0;
    }
  }

  static const char* typeName(int type) {
    switch (type) {
      case TINYGLTF_TYPE_SCALAR:
        return "SCALAR";
      case TINYGLTF_TYPE_VEC2:
        return "VEC2";
      case TINYGLTF_TYPE_VEC3:
        return "VEC3";
      case TINYGLTF_TYPE_VEC4:
        return "VEC4";
      default:
        return "a matrix or unknown type";
    }
  }

  // Start of `count` elements of `elem` bytes, `stride` apart, at `offset` in buffer view
  // `view`, after checking the view lies in its buffer and the elements lie in the view.
  const std::uint8_t* viewBytes(int view, std::size_t offset, std::size_t stride, std::size_t count,
                                std::size_t elem, const std::string& what) const {
    if (view < 0 || static_cast<std::size_t>(view) >= model_.bufferViews.size()) {
      fail(what + " refers to buffer view " + std::to_string(view) + ", but the file has " +
           std::to_string(model_.bufferViews.size()));
    }
    const tinygltf::BufferView& bv = model_.bufferViews[static_cast<std::size_t>(view)];
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model_.buffers.size()) {
      fail("buffer view " + std::to_string(view) + " refers to buffer " +
           std::to_string(bv.buffer) + ", but the file has " +
           std::to_string(model_.buffers.size()));
    }
    const std::size_t buffer_size = model_.buffers[static_cast<std::size_t>(bv.buffer)].data.size();
    if (bv.byteOffset > buffer_size || bv.byteLength > buffer_size - bv.byteOffset) {
      fail("buffer view " + std::to_string(view) + " (offset " + std::to_string(bv.byteOffset) +
           ", length " + std::to_string(bv.byteLength) + ") lies outside buffer " +
           std::to_string(bv.buffer) + " (" + std::to_string(buffer_size) + " bytes)");
    }
    if (count > 0 &&
        (offset > bv.byteLength || stride * (count - 1) + elem > bv.byteLength - offset)) {
      fail(what + " reads past the end of buffer view " + std::to_string(view) + " (needs " +
           std::to_string(offset + stride * (count - 1) + elem) + " bytes, the view has " +
           std::to_string(bv.byteLength) + ")");
    }
    return model_.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset + offset;
  }

  // The accessor's elements as `T`, component by component, sparse substitution applied.
  template <typename T>
  std::vector<T> readAccessor(int index, const std::string& where, const std::string& semantic,
                              int want_type, bool integer_only) const {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size()) {
      fail(where + ": " + semantic + " refers to accessor " + std::to_string(index) +
           ", but the file has " + std::to_string(model_.accessors.size()));
    }
    const tinygltf::Accessor& acc = model_.accessors[static_cast<std::size_t>(index)];
    const std::string what = where + ": accessor " + std::to_string(index) + " (" + semantic + ")";
    if (acc.type != want_type) {
      fail(what + " has type " + typeName(acc.type) + ", expected " + typeName(want_type));
    }
    const int csize = componentSize(acc.componentType);
    if (csize == 0) fail(what + " has unknown component type " + std::to_string(acc.componentType));
    if (integer_only && (acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || acc.normalized ||
                         acc.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
                         acc.componentType == TINYGLTF_COMPONENT_TYPE_SHORT)) {
      fail(what + " must be unsigned byte, short or int, not normalized");
    }
    if (acc.count == 0) fail(what + " is empty");
    if (acc.count > options_.max_accessor_count) {
      fail(what + " count " + std::to_string(acc.count) + " is over the limit of " +
           std::to_string(options_.max_accessor_count));
    }
    const std::size_t ncomp = static_cast<std::size_t>(
        tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type)));
    const std::size_t elem = ncomp * static_cast<std::size_t>(csize);
    std::vector<T> out;
    if (acc.bufferView >= 0) {
      const std::size_t view_stride =
          static_cast<std::size_t>(acc.bufferView) < model_.bufferViews.size()
              ? model_.bufferViews[static_cast<std::size_t>(acc.bufferView)].byteStride
              : 0;
      const std::size_t stride = view_stride == 0 ? elem : view_stride;
      if (stride < elem || stride > 252 || stride % static_cast<std::size_t>(csize) != 0) {
        fail(what + ": byte stride " + std::to_string(stride) + " is invalid for " +
             std::to_string(elem) + "-byte elements");
      }
      const std::uint8_t* base =
          viewBytes(acc.bufferView, acc.byteOffset, stride, acc.count, elem, what);
      out.resize(acc.count * ncomp);
      for (std::size_t i = 0; i < acc.count; ++i) {
        for (std::size_t c = 0; c < ncomp; ++c) {
          out[i * ncomp + c] = static_cast<T>(
              readComponent(base + i * stride + c * csize, acc.componentType, acc.normalized));
        }
      }
    } else {
      out.assign(acc.count * ncomp, T{0});  // glTF: no buffer view means zeros (+ sparse)
    }
    if (acc.sparse.isSparse) applySparse(acc, what, ncomp, csize, out);
    return out;
  }

  template <typename T>
  void applySparse(const tinygltf::Accessor& acc, const std::string& what, std::size_t ncomp,
                   int csize, std::vector<T>& out) const {
    const int count = acc.sparse.count;
    if (count < 1 || static_cast<std::size_t>(count) > acc.count) {
      fail(what + ": sparse count " + std::to_string(count) + " is not within 1.." +
           std::to_string(acc.count));
    }
    const int itype = acc.sparse.indices.componentType;
    const int isize = componentSize(itype);
    if (isize == 0 || itype == TINYGLTF_COMPONENT_TYPE_FLOAT ||
        itype == TINYGLTF_COMPONENT_TYPE_BYTE || itype == TINYGLTF_COMPONENT_TYPE_SHORT) {
      fail(what + ": sparse indices must be unsigned byte, short or int");
    }
    if (acc.sparse.indices.byteOffset < 0 || acc.sparse.values.byteOffset < 0) {
      fail(what + ": negative sparse byteOffset");
    }
    const std::size_t n = static_cast<std::size_t>(count);
    const std::size_t elem = ncomp * static_cast<std::size_t>(csize);
    const std::uint8_t* indices = viewBytes(
        acc.sparse.indices.bufferView, static_cast<std::size_t>(acc.sparse.indices.byteOffset),
        static_cast<std::size_t>(isize), n, static_cast<std::size_t>(isize),
        what + " sparse indices");
    const std::uint8_t* values = viewBytes(acc.sparse.values.bufferView,
                                           static_cast<std::size_t>(acc.sparse.values.byteOffset),
                                           elem, n, elem, what + " sparse values");
    for (std::size_t k = 0; k < n; ++k) {
      const double target = readComponent(indices + k * isize, itype, false);
      if (target >= static_cast<double>(acc.count)) {
        fail(what + ": sparse index " + std::to_string(static_cast<std::uint64_t>(target)) +
             " (entry " + std::to_string(k) + ") is past the accessor count " +
             std::to_string(acc.count));
      }
      const std::size_t t = static_cast<std::size_t>(target);
      for (std::size_t c = 0; c < ncomp; ++c) {
        out[t * ncomp + c] = static_cast<T>(
            readComponent(values + k * elem + c * csize, acc.componentType, acc.normalized));
      }
    }
  }

  template <typename V>
  std::vector<V> readVectors(int index, const std::string& where, const std::string& semantic,
                             int want_type) const {
    const std::vector<float> flat = readAccessor<float>(index, where, semantic, want_type, false);
    const std::size_t n = static_cast<std::size_t>(V::length());
    std::vector<V> out(flat.size() / n);
    for (std::size_t i = 0; i < out.size(); ++i) {
      for (std::size_t c = 0; c < n; ++c) out[i][static_cast<int>(c)] = flat[i * n + c];
    }
    for (std::size_t i = 0; i < flat.size(); ++i) {
      if (!std::isfinite(flat[i])) {
        fail(where + ": accessor " + std::to_string(index) + " (" + semantic + ") element " +
             std::to_string(i / n) + " is NaN or infinite");
      }
    }
    return out;
  }

  // --- meshes -------------------------------------------------------------------------------

  std::vector<PrimitiveMesh> convertMesh(int mesh_index) {
    const tinygltf::Mesh& gm = model_.meshes[static_cast<std::size_t>(mesh_index)];
    std::vector<PrimitiveMesh> out;
    for (std::size_t p = 0; p < gm.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = gm.primitives[p];
      const std::string where =
          "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(p);
      if (prim.mode != TINYGLTF_MODE_TRIANGLES) {
        static const char* kModes[] = {"POINTS",    "LINES",          "LINE_LOOP",   "LINE_STRIP",
                                       "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"};
        const std::string mode = prim.mode >= 0 && prim.mode <= 6
                                     ? kModes[prim.mode]
                                     : "mode " + std::to_string(prim.mode);
        warn(where + ": skipped: " + mode + " primitives are not supported, only TRIANGLES");
        continue;
      }
      out.push_back(convertPrimitive(prim, mesh_index, static_cast<int>(p), where));
      out.back().mesh.name = gm.name;
      if (gm.primitives.size() > 1) out.back().mesh.name += "/" + std::to_string(p);
    }
    return out;
  }

  PrimitiveMesh convertPrimitive(const tinygltf::Primitive& prim, int mesh_index, int p,
                                 const std::string& where) {
    PrimitiveMesh pm;
    pm.mesh_index = mesh_index;
    pm.primitive_index = p;
    pm.material = prim.material;
    Mesh& m = pm.mesh;
    const auto attr = [&](const char* name) {
      const auto it = prim.attributes.find(name);
      return it == prim.attributes.end() ? -1 : it->second;
    };
    const int pos = attr("POSITION");
    if (pos < 0) fail(where + ": no POSITION attribute");
    if (static_cast<std::size_t>(pos) < model_.accessors.size() &&
        model_.accessors[static_cast<std::size_t>(pos)].count > options_.max_vertices) {
      fail(where + ": accessor " + std::to_string(pos) + " (POSITION) has " +
           std::to_string(model_.accessors[static_cast<std::size_t>(pos)].count) +
           " vertices, over the limit of " + std::to_string(options_.max_vertices));
    }
    m.positions = readVectors<glm::vec3>(pos, where, "POSITION", TINYGLTF_TYPE_VEC3);
    const std::size_t n = m.positions.size();
    const auto sameCount = [&](std::size_t count, int accessor, const char* name) {
      if (count != n) {
        fail(where + ": accessor " + std::to_string(accessor) + " (" + name + ") has " +
             std::to_string(count) + " elements, POSITION has " + std::to_string(n));
      }
    };
    if (const int a = attr("NORMAL"); a >= 0) {
      m.normals = readVectors<glm::vec3>(a, where, "NORMAL", TINYGLTF_TYPE_VEC3);
      sameCount(m.normals.size(), a, "NORMAL");
      pm.had_normals = true;
    }
    if (const int a = attr("TANGENT"); a >= 0) {
      m.tangents = readVectors<glm::vec4>(a, where, "TANGENT", TINYGLTF_TYPE_VEC4);
      sameCount(m.tangents.size(), a, "TANGENT");
    }
    if (const int a = attr("TEXCOORD_0"); a >= 0) {
      m.uv0 = readVectors<glm::vec2>(a, where, "TEXCOORD_0", TINYGLTF_TYPE_VEC2);
      sameCount(m.uv0.size(), a, "TEXCOORD_0");
      pm.uv_accessor[0] = a;
    }
    if (const int a = attr("TEXCOORD_1"); a >= 0) {
      m.uv1 = readVectors<glm::vec2>(a, where, "TEXCOORD_1", TINYGLTF_TYPE_VEC2);
      sameCount(m.uv1.size(), a, "TEXCOORD_1");
      pm.uv_accessor[1] = a;
    }
    if (prim.indices >= 0) {
      m.indices =
          readAccessor<std::uint32_t>(prim.indices, where, "indices", TINYGLTF_TYPE_SCALAR, true);
      if (const auto bad = firstIndexOutOfRange(m)) {
        fail(where + ": accessor " + std::to_string(prim.indices) + " (indices): index " +
             std::to_string(m.indices[*bad]) + " at position " + std::to_string(*bad) +
             " is past the vertex count " + std::to_string(n));
      }
    } else {
      m.indices.resize(n);
      for (std::size_t i = 0; i < n; ++i) m.indices[i] = static_cast<std::uint32_t>(i);
    }
    if (m.indices.size() % 3 != 0) {
      fail(where + ": " + std::to_string(m.indices.size()) +
           (prim.indices >= 0 ? " indices" : " vertices (not indexed)") +
           " is not a multiple of 3 for TRIANGLES");
    }
    const std::size_t dropped = removeDegenerateTriangles(m);
    if (dropped > 0 && m.indices.empty()) {
      fail(where + ": all " + std::to_string(dropped) + " triangles are degenerate (zero area)");
    }
    if (dropped > 0) {
      warn(where + ": dropped " + std::to_string(dropped) + " degenerate (zero-area) triangles");
    }
    return pm;
  }

  // --- materials ----------------------------------------------------------------------------

  const json* arrayEntry(const char* key, int index) const {
    const auto array = doc_.find(key);
    if (array == doc_.end() || !array->is_array() || index < 0 ||
        static_cast<std::size_t>(index) >= array->size()) {
      return nullptr;
    }
    const json& m = (*array)[static_cast<std::size_t>(index)];
    return m.is_object() ? &m : nullptr;
  }
  const json* materialJson(int material) const { return arrayEntry("materials", material); }

  static const json* member(const json* object, const char* key) {
    if (!object || !object->is_object()) return nullptr;
    const auto it = object->find(key);
    return it == object->end() ? nullptr : &*it;
  }

  std::optional<MeshRole> roleFromExtras(const json* object, const std::string& what) const {
    const json* role = member(member(object, "extras"), "skin_role");
    if (!role) return std::nullopt;
    if (role->is_string()) {
      const std::string r = role->get<std::string>();
      if (r == "skin") return MeshRole::kSkin;
      if (r == "hair") return MeshRole::kHair;
      if (r == "opaque") return MeshRole::kOpaque;
    }
    fail(what + ": extras skin_role is " + role->dump() + ", expected \"skin\", \"hair\" or " +
         "\"opaque\"");
  }

  Image textureImage(int texture, const std::string& what) const {
    if (texture < 0 || static_cast<std::size_t>(texture) >= model_.textures.size()) {
      fail(what + " refers to texture " + std::to_string(texture) + ", but the file has " +
           std::to_string(model_.textures.size()));
    }
    const int source = model_.textures[static_cast<std::size_t>(texture)].source;
    if (source < 0 || static_cast<std::size_t>(source) >= model_.images.size()) {
      fail(what + ": texture " + std::to_string(texture) +
           " has no image source this loader reads (KHR_texture_basisu and EXT_texture_webp " +
           "sources are not supported)");
    }
    const tinygltf::Image& gi = model_.images[static_cast<std::size_t>(source)];
    const std::string name = gi.uri.empty() ? std::string() : " '" + gi.uri + "'";
    if (gi.image.empty()) {
      fail(what + ": image " + std::to_string(source) + name +
           " could not be loaded (file missing or unreadable)");
    }
    Image img;
    img.width = gi.width;
    img.height = gi.height;
    img.channels = gi.component;
    if (gi.bits != 8 || img.channels < 1 || img.channels > 4 ||
        gi.image.size() != static_cast<std::size_t>(img.width) * img.height * img.channels) {
      fail(what + ": image " + std::to_string(source) + name + " has an unexpected pixel layout");
    }
    img.pixels = gi.image;
    return img;
  }

  static Image channel(const Image& src, int c) {
    Image out;
    out.width = src.width;
    out.height = src.height;
    out.channels = 1;
    out.pixels.resize(static_cast<std::size_t>(src.width) * src.height);
    const int from = std::min(c, src.channels - 1);
    for (int y = 0; y < src.height; ++y) {
      for (int x = 0; x < src.width; ++x) {
        out.pixels[static_cast<std::size_t>(y) * src.width + x] = src.at(x, y, from);
      }
    }
    return out;
  }

  void warnTexCoord(int tex_coord, const std::string& what) {
    if (tex_coord != 0) {
      warn(what + " uses TEXCOORD_" + std::to_string(tex_coord) +
           "; material textures are sampled with TEXCOORD_0");
    }
  }

  Material convertMaterial(int index) {
    Material mat;
    if (index < 0) return mat;
    if (static_cast<std::size_t>(index) >= model_.materials.size()) {
      fail("material " + std::to_string(index) + " does not exist (the file has " +
           std::to_string(model_.materials.size()) + ")");
    }
    const tinygltf::Material& gm = model_.materials[static_cast<std::size_t>(index)];
    const std::string where = "material " + std::to_string(index);
    mat.name = gm.name;
    const auto& pbr = gm.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4) {
      mat.base_color_factor = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                        pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
    }
    if (pbr.baseColorTexture.index >= 0) {
      mat.base_color = textureImage(pbr.baseColorTexture.index, where + " baseColorTexture");
      warnTexCoord(pbr.baseColorTexture.texCoord, where + " baseColorTexture");
    }
    mat.roughness = static_cast<float>(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
    if (pbr.metallicRoughnessTexture.index >= 0) {
      const Image mr =
          textureImage(pbr.metallicRoughnessTexture.index, where + " metallicRoughnessTexture");
      // One roughness per material drives the specular lobe: the mean of the G channel.
      double sum = 0.0;
      const int g = std::min(1, mr.channels - 1);
      for (int y = 0; y < mr.height; ++y) {
        for (int x = 0; x < mr.width; ++x) sum += mr.at(x, y, g);
      }
      mat.roughness *= static_cast<float>(sum / (255.0 * mr.width * mr.height));
    }
    if (gm.normalTexture.index >= 0) {
      mat.normal_map = textureImage(gm.normalTexture.index, where + " normalTexture");
      mat.normal_scale = static_cast<float>(gm.normalTexture.scale);
      warnTexCoord(gm.normalTexture.texCoord, where + " normalTexture");
    }
    if (gm.occlusionTexture.index >= 0) {
      mat.occlusion_map = textureImage(gm.occlusionTexture.index, where + " occlusionTexture");
      mat.occlusion_strength = static_cast<float>(gm.occlusionTexture.strength);
      warnTexCoord(gm.occlusionTexture.texCoord, where + " occlusionTexture");
    }
    mat.alpha_cutoff = static_cast<float>(gm.alphaCutoff);
    const json* extras = member(materialJson(index), "extras");
    if (const json* k = member(extras, "skin_kernel_size_texture")) {
      if (!k->is_number_integer())
        fail(where + ": extras skin_kernel_size_texture is not an index");
      mat.kernel_size_map =
          channel(textureImage(k->get<int>(), where + " skin_kernel_size_texture"), 0);
    } else if (const json* t = member(member(member(materialJson(index), "extensions"),
                                             "KHR_materials_diffuse_transmission"),
                                      "diffuseTransmissionTexture")) {
      const json* ti = member(t, "index");
      if (!ti || !ti->is_number_integer()) {
        fail(where + ": diffuseTransmissionTexture has no texture index");
      }
      mat.kernel_size_map =
          channel(textureImage(ti->get<int>(), where + " diffuseTransmissionTexture"), 3);
    }
    if (const json* s = member(extras, "skin_specular_texture")) {
      if (!s->is_number_integer()) fail(where + ": extras skin_specular_texture is not an index");
      mat.specular_map = textureImage(s->get<int>(), where + " skin_specular_texture");
    }
    if (const json* s = member(extras, "skin_specular_intensity")) {
      if (!s->is_number()) fail(where + ": extras skin_specular_intensity is not a number");
      mat.specular_intensity = s->get<float>();
    }
    return mat;
  }

  // --- side-car -----------------------------------------------------------------------------

  const Image& sidecarImage(const std::string& relative, const std::string& what, bool flip_y) {
    const std::string path = !relative.empty() && relative[0] == '/'
                                 ? relative
                                 : dirName(sidecar_.path) + "/" + relative;
    const std::string key = (flip_y ? "flipped:" : "") + path;
    if (const auto it = sidecar_images_.find(key); it != sidecar_images_.end()) return it->second;
    std::vector<std::uint8_t> bytes;
    std::string why;
    const auto sfail = [&](const std::string& msg) -> void {
      throw InputError(sidecar_.path + ": " + what + ": " + msg);
    };
    if (!readFileCapped(path, options_.max_file_bytes, &bytes, &why)) {
      sfail("cannot read '" + relative + "' (" + why + ")");
    }
    if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      sfail("'" + relative + "' is too large");
    }
    int w = 0, h = 0, comp = 0;
    const int size = static_cast<int>(bytes.size());
    if (!pngChunksFit(bytes.data(), bytes.size())) sfail("'" + relative + "' is a truncated PNG");
    if (!stbi_info_from_memory(bytes.data(), size, &w, &h, &comp)) {
      sfail("cannot decode '" + relative + "' (" + stbi_failure_reason() + ")");
    }
    if (static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) > options_.max_image_pixels) {
      sfail("'" + relative + "' is over the limit of " + std::to_string(options_.max_image_pixels) +
            " pixels");
    }
    unsigned char* px = stbi_load_from_memory(bytes.data(), size, &w, &h, &comp, 0);
    if (!px) sfail("cannot decode '" + relative + "' (" + stbi_failure_reason() + ")");
    Image img;
    img.width = w;
    img.height = h;
    img.channels = comp;
    img.pixels.assign(px, px + static_cast<std::size_t>(w) * h * comp);
    stbi_image_free(px);
    if (flip_y) {
      const std::size_t row = static_cast<std::size_t>(w) * comp;
      for (int y = 0; y < h / 2; ++y) {
        std::swap_ranges(img.pixels.begin() + static_cast<std::ptrdiff_t>(y * row),
                         img.pixels.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                         img.pixels.begin() + static_cast<std::ptrdiff_t>((h - 1 - y) * row));
      }
    }
    return sidecar_images_.emplace(key, std::move(img)).first->second;
  }

  void applySidecarEntry(const SidecarEntry& e, const std::string& what, SceneObject& obj) {
    if (e.role) obj.role = *e.role;
    const auto image = [&](const std::string& file, const char* key) -> const Image& {
      return sidecarImage(file, what + " " + key, e.flip_y);
    };
    if (e.base_color) obj.material.base_color = image(*e.base_color, "base_color");
    if (e.normal) obj.material.normal_map = image(*e.normal, "normal");
    if (e.specular) obj.material.specular_map = image(*e.specular, "specular");
    if (e.kernel_size) obj.material.kernel_size_map = image(*e.kernel_size, "kernel_size");
    if (e.occlusion) obj.material.occlusion_map = image(*e.occlusion, "occlusion");
    if (e.normal_scale) obj.material.normal_scale = *e.normal_scale;
    if (e.roughness) obj.material.roughness = *e.roughness;
    if (e.specular_intensity) obj.material.specular_intensity = *e.specular_intensity;
  }

  void applySidecar(const std::string& mesh_name, SceneObject& obj) {
    if (sidecar_.path.empty()) return;
    const auto apply = [&](const std::map<std::string, SidecarEntry>& entries, const char* kind,
                           const std::string& name) {
      for (const std::string& key : {std::string("*"), name}) {
        if (const auto it = entries.find(key); it != entries.end()) {
          used_sidecar_keys_.insert(std::string(kind) + "/" + key);
          applySidecarEntry(it->second, std::string(kind) + " '" + key + "'", obj);
        }
      }
    };
    apply(sidecar_.meshes, "meshes", mesh_name);
    apply(sidecar_.materials, "materials", obj.material.name);
  }

  // --- scene --------------------------------------------------------------------------------

  glm::mat4 localTransform(const tinygltf::Node& node, int index) const {
    const std::string where = "node " + std::to_string(index);
    for (const std::vector<double>* v :
         {&node.matrix, &node.translation, &node.rotation, &node.scale}) {
      for (double d : *v) {
        if (!std::isfinite(d)) fail(where + ": transform holds NaN or infinite values");
      }
    }
    if (!node.matrix.empty()) {
      if (node.matrix.size() != 16) fail(where + ": matrix must have 16 numbers");
      glm::mat4 m;
      for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(node.matrix[i]);
      return m;
    }
    glm::mat4 t(1.0f), r(1.0f), s(1.0f);
    if (!node.translation.empty()) {
      if (node.translation.size() != 3) fail(where + ": translation must have 3 numbers");
      t = glm::translate(glm::mat4(1.0f),
                         glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
    }
    if (!node.rotation.empty()) {
      if (node.rotation.size() != 4) fail(where + ": rotation must have 4 numbers");
      glm::quat q(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                  static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
      if (glm::length(q) < 1e-6f) fail(where + ": rotation is a zero quaternion");
      r = glm::mat4_cast(glm::normalize(q));
    }
    if (!node.scale.empty()) {
      if (node.scale.size() != 3) fail(where + ": scale must have 3 numbers");
      s = glm::scale(glm::mat4(1.0f), glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
    }
    return t * r * s;
  }

  void visitNode(int index, const glm::mat4& parent, int depth) {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.nodes.size()) {
      fail("node " + std::to_string(index) + " does not exist (the file has " +
           std::to_string(model_.nodes.size()) + ")");
    }
    if (depth > kMaxNodeDepth || ++node_visits_ > kMaxNodeVisits) {
      fail("node " + std::to_string(index) + ": hierarchy deeper than " +
           std::to_string(kMaxNodeDepth) + " levels or too many instances (a cycle?)");
    }
    const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(index)];
    const glm::mat4 world = parent * localTransform(node, index);
    if (node.mesh >= 0) {
      if (static_cast<std::size_t>(node.mesh) >= model_.meshes.size()) {
        fail("node " + std::to_string(index) + " refers to mesh " + std::to_string(node.mesh) +
             ", but the file has " + std::to_string(model_.meshes.size()));
      }
      instances_.push_back({node.mesh, world});
    }
    if (node.camera >= 0 && !camera_world_) {
      if (static_cast<std::size_t>(node.camera) < model_.cameras.size() &&
          model_.cameras[static_cast<std::size_t>(node.camera)].type == "perspective") {
        camera_world_ = world;
        camera_index_ = node.camera;
      } else {
        warn("node " + std::to_string(index) + ": camera " + std::to_string(node.camera) +
             " is not a perspective camera; ignored");
      }
    }
    for (int child : node.children) visitNode(child, world, depth + 1);
  }

  void collectInstances() {
    int scene = model_.defaultScene;
    if (scene >= static_cast<int>(model_.scenes.size())) {
      fail("default scene " + std::to_string(scene) + " does not exist");
    }
    if (scene < 0 && !model_.scenes.empty()) scene = 0;
    scene_index_ = scene;
    if (scene >= 0) {
      for (int root : model_.scenes[static_cast<std::size_t>(scene)].nodes) {
        visitNode(root, glm::mat4(1.0f), 0);
      }
      return;
    }
    // No scene: every node nobody lists as a child is a root; no nodes: every mesh once.
    std::vector<bool> is_child(model_.nodes.size(), false);
    for (const tinygltf::Node& n : model_.nodes) {
      for (int c : n.children) {
        if (c >= 0 && static_cast<std::size_t>(c) < is_child.size()) {
          is_child[static_cast<std::size_t>(c)] = true;
        }
      }
    }
    for (std::size_t i = 0; i < model_.nodes.size(); ++i) {
      if (!is_child[i]) visitNode(static_cast<int>(i), glm::mat4(1.0f), 0);
    }
    if (model_.nodes.empty()) {
      for (std::size_t i = 0; i < model_.meshes.size(); ++i) {
        instances_.push_back({static_cast<int>(i), glm::mat4(1.0f)});
      }
    }
  }

  // See "Light-map UVs" in the header. `set` is the TEXCOORD set the unwrap came from.
  void remapLightMapUvs(const PrimitiveMesh& pm, Mesh& m, const std::string& where, int set) {
    std::vector<glm::vec2> remapped = m.lightMapUv();
    const UvRange was = remapUvsIntoUnitSquare(remapped);
    const std::optional<UvOverlap> overlap = measureUvOverlap(remapped, m.indices);
    std::ostringstream msg;
    msg << where << " (skin): accessor " << pm.uv_accessor[set] << " (TEXCOORD_" << set
        << ") spans (" << was.min.x << ", " << was.min.y << ")..(" << was.max.x << ", " << was.max.y
        << "), outside [0,1]: remapped into [0,1] for the light map; material "
        << "textures keep the original UVs";
    if (!overlap) msg << " (overlaps not checked: the unwrap is too large for the quick check)";
    warn(msg.str());
    if (overlap && overlap->overlapping_texels > 0) {
      std::ostringstream o;
      o.precision(3);
      o << where << " (skin): the remapped light-map charts overlap: "
        << 100.0 * static_cast<double>(overlap->overlapping_texels) /
               static_cast<double>(overlap->covered_texels)
        << "% of the covered light-map texels are covered more than once, so those surfaces "
        << "share irradiance (a TEXCOORD_1 unwrap without overlaps avoids it)";
      warn(o.str());
    }
    m.uv1 = std::move(remapped);
  }

  void finishObject(const PrimitiveMesh& pm, SceneObject& obj) {
    const std::string where = "mesh " + std::to_string(pm.mesh_index) + " primitive " +
                              std::to_string(pm.primitive_index);
    Mesh& m = obj.mesh;
    if (obj.role == MeshRole::kSkin) {
      const int set = m.uv1.empty() ? 0 : 1;
      if (m.lightMapUv().empty()) {
        fail(where +
             " (skin): no TEXCOORD_0: texture-space rendering needs a UV unwrap (mark "
             "it \"opaque\" with extras skin_role or the side-car if it is not skin)");
      }
      if (options_.light_map_uvs == LightMapUvPolicy::kRemap &&
          firstUvOutsideUnitSquare(m.lightMapUv())) {
        remapLightMapUvs(pm, m, where, set);
      }
      // Still outside: the policy is kReject, or every UV is the same point (nothing to fit).
      if (const auto bad = firstUvOutsideUnitSquare(m.lightMapUv())) {
        const glm::vec2 uv = m.lightMapUv()[*bad];
        std::ostringstream msg;
        msg << where << " (skin): accessor " << pm.uv_accessor[set] << " (TEXCOORD_" << set
            << ") vertex " << *bad << " has UV (" << uv.x << ", " << uv.y
            << ") outside [0,1]: the light-map unwrap must lie inside the atlas";
        fail(msg.str());
      }
    }
    if (m.normals.empty()) {
      computeSmoothNormals(m);
    } else if (!normalizeNormals(m.normals)) {
      warn(where + ": zero-length normals in the file; computed smooth normals instead");
      computeSmoothNormals(m);
    }
    if (!m.tangents.empty()) {
      for (glm::vec4& t : m.tangents) {
        glm::vec3 xyz(t);
        const float len = glm::length(xyz);
        xyz = len > 1e-8f ? xyz / len : glm::vec3(1.0f, 0.0f, 0.0f);
        t = glm::vec4(xyz, t.w < 0.0f ? -1.0f : 1.0f);
      }
    } else if (obj.material.normal_map) {
      if (m.uv0.empty()) {
        warn(where +
             ": material has a normal map but the mesh has no TEXCOORD_0; normal map "
             "ignored");
        obj.material.normal_map.reset();
      } else {
        computeTangents(m, m.uv0);
      }
    }
  }

  Scene buildScene() {
    collectInstances();
    Scene scene;
    scene.name = stemOf(file_);
    std::map<int, std::vector<PrimitiveMesh>> meshes;
    std::map<int, Material> materials;
    for (const Instance& inst : instances_) {
      auto it = meshes.find(inst.mesh);
      if (it == meshes.end()) it = meshes.emplace(inst.mesh, convertMesh(inst.mesh)).first;
      for (const PrimitiveMesh& pm : it->second) {
        auto mit = materials.find(pm.material);
        if (mit == materials.end()) {
          mit = materials.emplace(pm.material, convertMaterial(pm.material)).first;
        }
        SceneObject obj;
        obj.mesh = pm.mesh;
        obj.material = mit->second;
        obj.model = inst.world;
        const std::string alpha =
            pm.material >= 0 ? model_.materials[static_cast<std::size_t>(pm.material)].alphaMode
                             : "OPAQUE";
        obj.role = alpha == "BLEND" || alpha == "MASK" ? MeshRole::kHair : MeshRole::kSkin;
        const std::string mesh_what = "mesh " + std::to_string(pm.mesh_index);
        if (auto r = roleFromExtras(arrayEntry("meshes", pm.mesh_index), mesh_what)) {
          obj.role = *r;
        }
        if (auto r = roleFromExtras(materialJson(pm.material),
                                    "material " + std::to_string(pm.material))) {
          obj.role = *r;
        }
        applySidecar(model_.meshes[static_cast<std::size_t>(pm.mesh_index)].name, obj);
        finishObject(pm, obj);
        scene.objects.push_back(std::move(obj));
      }
    }
    if (scene.objects.empty()) fail("no triangle meshes in the scene to render");
    for (const auto& [kind, entries] :
         {std::pair{"meshes", &sidecar_.meshes}, std::pair{"materials", &sidecar_.materials}}) {
      for (const auto& entry : *entries) {
        if (!used_sidecar_keys_.count(std::string(kind) + "/" + entry.first)) {
          warnings_.push_back(sidecar_.path + ": " + kind + " '" + entry.first +
                              "' matches nothing in " + file_);
        }
      }
    }
    applyUnits(scene);
    applyCamera(scene);
    if (!scene.camera_from_file) {
      scene.camera = frameBounds(worldBounds(scene), Camera{}.vertical_fov_deg, 1.0f);
    }
    readLights(scene);
    if (scene.lights.empty()) scene.lights = cameraRelativeRig(scene.camera);
    return scene;
  }

  // defaultLightRig() is given for a camera on +Z looking down -Z; turned with the actual
  // camera, the key light still comes from the viewer's upper left front (a file's camera
  // may look from any side; for a framed camera the turn is the identity).
  static std::vector<DirectionalLight> cameraRelativeRig(const Camera& cam) {
    std::vector<DirectionalLight> rig = defaultLightRig();
    const glm::vec3 back = glm::normalize(cam.position - cam.target);
    const glm::vec3 side = glm::cross(cam.up, back);
    if (!std::isfinite(back.x + back.y + back.z) || !(glm::length(side) > 1e-6f)) return rig;
    const glm::vec3 right = glm::normalize(side);
    const glm::vec3 up = glm::cross(back, right);
    for (DirectionalLight& l : rig) {
      const glm::vec3 d = l.direction;
      l.direction = glm::normalize(d.x * right + d.y * up + d.z * back);
    }
    return rig;
  }

  // Scene extras {"skin_lights": [...]}, as gltf_writer writes them.
  void readLights(Scene& scene) const {
    const json* lights =
        member(member(arrayEntry("scenes", scene_index_), "extras"), "skin_lights");
    if (!lights) return;
    const std::string where = "scene " + std::to_string(scene_index_) + " extras skin_lights";
    if (!lights->is_array()) fail(where + " is not an array");
    const auto vec3 = [&](const json* j, glm::vec3 fallback) {
      if (!j) return fallback;
      if (!j->is_array() || j->size() != 3 || !(*j)[0].is_number() || !(*j)[1].is_number() ||
          !(*j)[2].is_number()) {
        fail(where + ": expected an array of 3 numbers, got " + j->dump());
      }
      return glm::vec3((*j)[0].get<float>(), (*j)[1].get<float>(), (*j)[2].get<float>());
    };
    for (const json& l : *lights) {
      DirectionalLight light;
      light.direction = vec3(member(&l, "direction"), light.direction);
      light.color = vec3(member(&l, "color"), light.color);
      if (const json* i = member(&l, "intensity"); i && i->is_number()) {
        light.intensity = i->get<float>();
      }
      if (const json* c = member(&l, "casts_shadow"); c && c->is_boolean()) {
        light.casts_shadow = c->get<bool>();
      }
      const float len = glm::length(light.direction);
      if (!(len > 0.0f) || !std::isfinite(len)) fail(where + ": zero or invalid direction");
      light.direction /= len;
      scene.lights.push_back(light);
    }
  }

  void applyUnits(Scene& scene) {
    const Bounds b = worldBounds(scene);
    const glm::vec3 size = b.max - b.min;
    const float extent = std::max(size.x, std::max(size.y, size.z));
    if (!(extent > 0.0f)) fail("the scene has zero extent");
    if (options_.unit_policy == UnitPolicy::kKeep ||
        (extent >= options_.min_extent_m && extent <= options_.max_extent_m)) {
      return;
    }
    std::ostringstream msg;
    msg << "the scene is " << extent << " m across, outside " << options_.min_extent_m << ".."
        << options_.max_extent_m << " m for a head (authored in other units?)";
    if (options_.unit_policy == UnitPolicy::kReject) fail(msg.str());
    // Authored in cm, mm, dm...: the power of ten that makes it head-sized (0.1..0.5 m).
    // Otherwise the units are arbitrary (the LeePerrySmith scan is 8.6 units across): scale
    // it to a nominal 0.25 m head.
    float scale = 0.0f;
    for (int k : {1, -1, 2, -2, 3, -3}) {
      const float candidate = std::pow(10.0f, static_cast<float>(k));
      if (extent * candidate >= 0.1f && extent * candidate <= 0.5f) {
        scale = candidate;
        break;
      }
    }
    if (scale == 0.0f) {
      scale = 0.25f / extent;
      msg << ", not a power of ten from a head's size";
    }
    msg << ": rescaled by " << scale << " to " << extent * scale << " m";
    warn(msg.str());
    const glm::mat4 s = glm::scale(glm::mat4(1.0f), glm::vec3(scale));
    for (SceneObject& o : scene.objects) o.model = s * o.model;
    unit_scale_ = scale;
  }

  void applyCamera(Scene& scene) {
    if (!camera_world_) return;
    const tinygltf::PerspectiveCamera& pc =
        model_.cameras[static_cast<std::size_t>(camera_index_)].perspective;
    const glm::mat4 world = glm::scale(glm::mat4(1.0f), glm::vec3(unit_scale_)) * *camera_world_;
    Camera& cam = scene.camera;
    cam.position = glm::vec3(world * glm::vec4(0, 0, 0, 1));
    const glm::vec3 forward = glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
    const glm::vec3 up = glm::normalize(glm::vec3(world * glm::vec4(0, 1, 0, 0)));
    if (!std::isfinite(forward.x + forward.y + forward.z + up.x + up.y + up.z) ||
        !(pc.yfov > 0.0) || !(pc.znear > 0.0)) {
      warn("camera " + std::to_string(camera_index_) +
           " is degenerate; framing the bounds instead");
      return;
    }
    const Bounds b = worldBounds(scene);
    float distance = glm::dot(b.center() - cam.position, forward);
    if (!(distance > 0.0f)) distance = std::max(b.radius(), 0.1f);
    cam.target = cam.position + forward * distance;
    cam.up = up;
    cam.vertical_fov_deg = static_cast<float>(pc.yfov * 180.0 / 3.14159265358979323846);
    cam.near_m = static_cast<float>(pc.znear) * unit_scale_;
    cam.far_m = pc.zfar > pc.znear ? static_cast<float>(pc.zfar) * unit_scale_
                                   : std::max(cam.near_m * 1000.0f, distance * 10.0f);
    scene.camera_from_file = true;
  }

  std::string file_;
  std::string base_dir_;
  LoadOptions options_;
  CallbackContext callbacks_;
  tinygltf::Model model_;
  json doc_;
  Sidecar sidecar_;
  std::map<std::string, Image> sidecar_images_;
  std::set<std::string> used_sidecar_keys_;
  std::vector<std::string> warnings_;
  std::vector<std::string> warn_lines_;
  std::vector<Instance> instances_;
  std::size_t node_visits_ = 0;
  std::optional<glm::mat4> camera_world_;
  int camera_index_ = -1;
  int scene_index_ = -1;
  float unit_scale_ = 1.0f;
};

Sidecar parseSidecar(const std::string& path, const LoadOptions& options,
                     std::vector<std::string>* warnings) {
  Sidecar sc;
  sc.path = path;
  const auto sfail = [&](const std::string& msg) -> void { throw InputError(path + ": " + msg); };
  std::vector<std::uint8_t> bytes;
  std::string why;
  if (!readFileCapped(path, std::min<std::size_t>(options.max_file_bytes, 16u << 20), &bytes,
                      &why)) {
    sfail("cannot read the side-car (" + why + ")");
  }
  if (jsonDepth(reinterpret_cast<const char*>(bytes.data()), bytes.size()) > kMaxJsonDepth) {
    sfail("JSON nested too deep");
  }
  json doc;
  try {
    doc = json::parse(bytes.begin(), bytes.end());
  } catch (const json::exception& e) {
    sfail(std::string("JSON error: ") + oneLine(e.what()));
  }
  if (!doc.is_object()) sfail("the top level is not an object");
  const auto parseEntry = [&](const std::string& what, const json& j) {
    SidecarEntry e;
    if (!j.is_object()) sfail(what + " is not an object");
    for (auto item = j.begin(); item != j.end(); ++item) {
      // Named copies: C++17 lambdas cannot capture structured bindings.
      const std::string key = item.key();
      const json& value = item.value();
      const auto str = [&]() {
        if (!value.is_string()) sfail(what + " " + key + " is not a string");
        return value.get<std::string>();
      };
      const auto num = [&]() {
        if (!value.is_number()) sfail(what + " " + key + " is not a number");
        return value.get<float>();
      };
      if (key == "role") {
        const std::string r = str();
        if (r == "skin") {
          e.role = MeshRole::kSkin;
        } else if (r == "hair") {
          e.role = MeshRole::kHair;
        } else if (r == "opaque") {
          e.role = MeshRole::kOpaque;
        } else {
          sfail(what + " role is \"" + r + "\", expected \"skin\", \"hair\" or \"opaque\"");
        }
      } else if (key == "base_color") {
        e.base_color = str();
      } else if (key == "normal") {
        e.normal = str();
      } else if (key == "specular") {
        e.specular = str();
      } else if (key == "kernel_size") {
        e.kernel_size = str();
      } else if (key == "occlusion") {
        e.occlusion = str();
      } else if (key == "normal_scale") {
        e.normal_scale = num();
      } else if (key == "roughness") {
        e.roughness = num();
      } else if (key == "specular_intensity") {
        e.specular_intensity = num();
      } else if (key == "flip_y") {
        if (!value.is_boolean()) sfail(what + " flip_y is not true or false");
        e.flip_y = value.get<bool>();
      } else {
        warnings->push_back(path + ": " + what + ": unknown key '" + key + "' ignored");
      }
    }
    return e;
  };
  for (const auto& [key, value] : doc.items()) {
    if (key != "meshes" && key != "materials") {
      warnings->push_back(path + ": unknown key '" + key + "' ignored");
      continue;
    }
    if (!value.is_object()) sfail(key + " is not an object of name → settings");
    auto& target = key == "meshes" ? sc.meshes : sc.materials;
    for (const auto& [name, entry] : value.items()) {
      target[name] = parseEntry(key + " '" + name + "'", entry);
    }
  }
  return sc;
}

LoadResult loadImpl(const std::uint8_t* data, std::size_t size, const std::string& name,
                    const std::string& base_dir, const std::string& sidecar_path,
                    const LoadOptions& options) {
  GltfLoader loader(name, base_dir, options);
  if (!sidecar_path.empty()) {
    std::vector<std::string> warnings;
    loader.setSidecar(parseSidecar(sidecar_path, options, &warnings));
    for (const std::string& w : warnings) loader.addWarning(w);
  }
  return loader.load(data, size);
}

}  // namespace

LoadResult loadGltfScene(const std::string& path, const LoadOptions& options) {
  std::vector<std::uint8_t> bytes;
  std::string why;
  if (!readFileCapped(path, options.max_file_bytes, &bytes, &why)) {
    throw InputError(path + ": cannot open (" + why + ")");
  }
  std::string sidecar = options.sidecar_path;
  if (sidecar.empty() && options.use_sidecar) {
    for (const std::string& candidate :
         {path + ".skin.json", dirName(path) + "/" + stemOf(path) + ".skin.json"}) {
      if (isFile(candidate)) {
        sidecar = candidate;
        break;
      }
    }
  }
  if (!options.use_sidecar) sidecar.clear();
  return loadImpl(bytes.data(), bytes.size(), path, dirName(path), sidecar, options);
}

LoadResult loadGltfSceneFromMemory(const std::uint8_t* data, std::size_t size,
                                   const std::string& display_name, const std::string& base_dir,
                                   const LoadOptions& options) {
  return loadImpl(data, size, display_name, base_dir,
                  options.use_sidecar ? options.sidecar_path : std::string(), options);
}

}  // namespace skin
