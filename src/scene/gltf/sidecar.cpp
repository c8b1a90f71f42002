#include "scene/gltf/sidecar.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>

#include <nlohmann/json.hpp>

#include "base/checked_arithmetic.hpp"
#include "base/image_io.hpp"
#include "scene/gltf/asset_paths.hpp"
#include "scene/gltf/file_io.hpp"
#include "scene/gltf/prescan.hpp"

namespace skin::gltf {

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

namespace {

std::uint64_t imageBytes(int width, int height, int channels) {
  return checkedMul<std::uint64_t>(
             checkedMul<std::uint64_t>(static_cast<std::uint64_t>(std::max(width, 0)),
                                       static_cast<std::uint64_t>(std::max(height, 0))),
             static_cast<std::uint64_t>(std::max(channels, 1)))
      .value_or(std::numeric_limits<std::uint64_t>::max());
}

}  // namespace

SidecarApplier::SidecarApplier(Sidecar sidecar, const LoadOptions& options, MemoryLedger* ledger)
    : sidecar_(std::move(sidecar)),
      max_file_bytes_(options.max_file_bytes),
      max_image_pixels_(options.max_image_pixels),
      ledger_(ledger) {
  if (!sidecar_.path.empty()) {
    allowed_folders_ = allowedFolders(dirName(sidecar_.path), options.asset_roots);
  }
}

const Image& SidecarApplier::loadImage(const std::string& relative, const std::string& what,
                                       bool flip_y) {
  const std::string path =
      !relative.empty() && relative[0] == '/' ? relative : dirName(sidecar_.path) + "/" + relative;
  const std::string key = (flip_y ? "flipped:" : "") + path;
  if (const auto it = images_.find(key); it != images_.end()) return it->second;
  std::vector<std::uint8_t> bytes;
  std::string why;
  const auto sfail = [&](const std::string& msg) -> void {
    throw InputError(sidecar_.path + ": " + what + ": " + msg);
  };
  std::string resolved;
  if (!confinedPath(path, allowed_folders_, &resolved)) {
    sfail("'" + relative + "' resolves to '" + resolved + "', outside the side-car's folder '" +
          allowed_folders_[0] + "' (--asset-root DIR allows another folder)");
  }
  if (!readFileCapped(path, max_file_bytes_, &bytes, &why)) {
    sfail("cannot read '" + relative + "' (" + why + ")");
  }
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    sfail("'" + relative + "' is too large");
  }
  if (!pngChunksFit(bytes.data(), bytes.size())) sfail("'" + relative + "' is a truncated PNG");
  ImageHeader header;
  if (!readPngOrJpegHeader(bytes.data(), bytes.size(), &header, &why)) {
    sfail("cannot decode '" + relative + "' (" + why + ")");
  }
  if (static_cast<std::uint64_t>(header.width) * static_cast<std::uint64_t>(header.height) >
      max_image_pixels_) {
    sfail("'" + relative + "' is over the limit of " + std::to_string(max_image_pixels_) +
          " pixels");
  }
  ledger_->charge(sidecar_.path + " " + what + " '" + relative + "' (" +
                      std::to_string(header.width) + "x" + std::to_string(header.height) + ")",
                  imageBytes(header.width, header.height, header.channels));
  DecodedImage decoded;
  if (!decodePngOrJpeg(bytes.data(), bytes.size(), 0, &decoded, &why)) {
    sfail("cannot decode '" + relative + "' (" + why + ")");
  }
  Image img;
  img.width = decoded.width;
  img.height = decoded.height;
  img.channels = decoded.channels;
  img.pixels = std::move(decoded.pixels);
  if (flip_y) {
    const std::size_t row = static_cast<std::size_t>(img.width) * img.channels;
    for (int y = 0; y < img.height / 2; ++y) {
      std::swap_ranges(
          img.pixels.begin() + static_cast<std::ptrdiff_t>(y * row),
          img.pixels.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
          img.pixels.begin() + static_cast<std::ptrdiff_t>((img.height - 1 - y) * row));
    }
  }
  return images_.emplace(key, std::move(img)).first->second;
}

void SidecarApplier::applyEntry(const SidecarEntry& e, const std::string& what, SceneObject& obj) {
  if (e.role) obj.role = *e.role;
  // Each object holds its own copy of the image: charged before it is copied.
  const auto image = [&](const std::string& file, const char* key) -> const Image& {
    const Image& img = loadImage(file, what + " " + key, e.flip_y);
    ledger_->charge(sidecar_.path + " " + what + " " + key + " copied into an object",
                    imageBytes(img.width, img.height, img.channels));
    return img;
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

void SidecarApplier::apply(const std::string& mesh_name, SceneObject& obj) {
  if (sidecar_.path.empty()) return;
  const auto applyMatching = [&](const std::map<std::string, SidecarEntry>& entries,
                                 const char* kind, const std::string& name) {
    for (const std::string& key : {std::string("*"), name}) {
      if (const auto it = entries.find(key); it != entries.end()) {
        used_keys_.insert(std::string(kind) + "/" + key);
        applyEntry(it->second, std::string(kind) + " '" + key + "'", obj);
      }
    }
  };
  applyMatching(sidecar_.meshes, "meshes", mesh_name);
  applyMatching(sidecar_.materials, "materials", obj.material.name);
}

void SidecarApplier::warnUnused(const std::string& file, std::vector<std::string>* warnings) const {
  for (const auto& [kind, entries] :
       {std::pair{"meshes", &sidecar_.meshes}, std::pair{"materials", &sidecar_.materials}}) {
    for (const auto& entry : *entries) {
      if (!used_keys_.count(std::string(kind) + "/" + entry.first)) {
        warnings->push_back(sidecar_.path + ": " + kind + " '" + entry.first +
                            "' matches nothing in " + file);
      }
    }
  }
}

}  // namespace skin::gltf
