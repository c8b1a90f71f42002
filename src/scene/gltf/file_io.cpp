#include "scene/gltf/file_io.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "base/checked_arithmetic.hpp"
#include "base/image_io.hpp"
#include "scene/gltf/asset_paths.hpp"

namespace skin::gltf {

namespace {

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

// --- tinygltf callbacks ---------------------------------------------------------------------

struct CallbackContext {
  bool allow_external_files = true;
  std::size_t max_file_bytes = 0;
  std::size_t max_image_pixels = 0;
  std::vector<std::string> allowed_folders;  // canonical
  const SceneDemand* demand = nullptr;
  MemoryLedger* ledger = nullptr;
  std::string budget_error;  // the ledger's refusal, rethrown after tinygltf returns
};

// tinygltf also looks for a URI in the working directory: only paths inside the allowed
// folders (after symlinks) exist for it. The pre-scan refused the URIs that escape by name.
bool fsFileExists(const std::string& path, void* user) {
  const auto* ctx = static_cast<const CallbackContext*>(user);
  std::string resolved;
  return ctx->allow_external_files && confinedPath(path, ctx->allowed_folders, &resolved) &&
         isFile(path);
}

// tinygltf's default expands paths with wordexp(); a URI is a path, not a shell word.
std::string fsExpandFilePath(const std::string& path, void*) {
  return path;
}

bool fsReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
  const auto* ctx = static_cast<const CallbackContext*>(user);
  std::string why = "external files are disabled for this load";
  std::string resolved;
  if (ctx->allow_external_files && !confinedPath(path, ctx->allowed_folders, &resolved)) {
    why = "resolves to '" + resolved + "', outside the model's folder";
  } else if (ctx->allow_external_files && readFileCapped(path, ctx->max_file_bytes, out, &why)) {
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

// Decodes with stb but checks the header first, so a PNG that claims 100000×100000 pixels
// is refused instead of allocated. Keeps the file's channel count and 8 bits per channel.
bool decodeImage(tinygltf::Image* image, const int image_idx, std::string* err, std::string*, int,
                 int, const unsigned char* bytes, int size, void* user) {
  auto* ctx = static_cast<CallbackContext*>(user);
  const std::uint32_t copies =
      image_idx >= 0 && static_cast<std::size_t>(image_idx) < ctx->demand->image_copies.size()
          ? ctx->demand->image_copies[static_cast<std::size_t>(image_idx)]
          : 1;
  if (copies == 0) return true;  // no used material reads it: left undecoded
  if (size <= 0 || !pngChunksFit(bytes, static_cast<std::size_t>(size))) {
    if (err) *err += "image " + std::to_string(image_idx) + ": truncated or corrupt PNG\n";
    return false;
  }
  ImageHeader header;
  std::string why;
  if (!readPngOrJpegHeader(bytes, static_cast<std::size_t>(size), &header, &why)) {
    if (err) *err += "image " + std::to_string(image_idx) + ": cannot decode (" + why + ")\n";
    return false;
  }
  const int w = header.width, h = header.height;
  if (w <= 0 || h <= 0 ||
      static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) > ctx->max_image_pixels) {
    if (err) {
      *err += "image " + std::to_string(image_idx) + ": " + std::to_string(w) + "x" +
              std::to_string(h) + " is over the limit of " + std::to_string(ctx->max_image_pixels) +
              " pixels\n";
    }
    return false;
  }
  const std::uint64_t pixel_bytes = static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) *
                                    static_cast<std::uint64_t>(std::max(header.channels, 1));
  try {
    ctx->ledger->charge("image " + std::to_string(image_idx) + " (" + std::to_string(w) + "x" +
                            std::to_string(h) + "x" + std::to_string(header.channels) +
                            " decoded, " + std::to_string(copies) + " copies)",
                        checkedMul<std::uint64_t>(pixel_bytes, copies)
                            .value_or(std::numeric_limits<std::uint64_t>::max()));
  } catch (const InputError& e) {
    ctx->budget_error = e.what();
    if (err) *err += std::string(e.what()) + "\n";
    return false;
  }
  DecodedImage decoded;
  if (!decodePngOrJpeg(bytes, static_cast<std::size_t>(size), 0, &decoded, &why)) {
    if (err) *err += "image " + std::to_string(image_idx) + ": cannot decode (" + why + ")\n";
    return false;
  }
  image->width = decoded.width;
  image->height = decoded.height;
  image->component = decoded.channels;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image = std::move(decoded.pixels);
  return true;
}

}  // namespace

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

void parseWithTinygltf(LoadContext& ctx, const std::uint8_t* data, std::size_t size, bool is_glb,
                       const std::string& base_dir, const SceneDemand& demand,
                       MemoryLedger& ledger) {
  CallbackContext callbacks;
  callbacks.allow_external_files = ctx.options.allow_external_files;
  callbacks.max_file_bytes = ctx.options.max_file_bytes;
  callbacks.max_image_pixels = ctx.options.max_image_pixels;
  callbacks.allowed_folders = allowedFolders(base_dir, ctx.options.asset_roots);
  callbacks.demand = &demand;
  callbacks.ledger = &ledger;
  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(&decodeImage, &callbacks);
  tinygltf::FsCallbacks fs{&fsFileExists, &fsExpandFilePath, &fsReadWholeFile, &fsWriteWholeFile,
                           &callbacks};
  gltf.SetFsCallbacks(fs);
  std::string err, warn_text;
  const bool ok = is_glb ? gltf.LoadBinaryFromMemory(&ctx.model, &err, &warn_text, data,
                                                     static_cast<unsigned int>(size), base_dir)
                         : gltf.LoadASCIIFromString(&ctx.model, &err, &warn_text,
                                                    reinterpret_cast<const char*>(data),
                                                    static_cast<unsigned int>(size), base_dir);
  if (!callbacks.budget_error.empty()) throw InputError(callbacks.budget_error);
  if (!ok) ctx.fail(err.empty() ? "tinygltf could not load it" : oneLine(err));
  for (const std::string& line : splitLines(warn_text)) ctx.warn(line);
}

}  // namespace skin::gltf
