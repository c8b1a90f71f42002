// The side-car file (`<file>.skin.json`, see "Side-car" in gltf_loader.hpp): parsing it, and
// applying its entries to the objects of one load.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "scene/gltf/memory_budget.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene.hpp"

namespace skin::gltf {

struct SidecarEntry {
  std::optional<MeshRole> role;
  std::optional<std::string> base_color, normal, specular, kernel_size, occlusion;
  std::optional<float> normal_scale, roughness, specular_intensity;
  bool flip_y = false;  // the entry's images keep v = 0 in their bottom row
};

struct Sidecar {
  std::string path;  // empty: no side-car
  std::map<std::string, SidecarEntry> meshes, materials;
};

// Reads and checks the side-car at `path`; unknown keys become warnings ("<path>: ...").
Sidecar parseSidecar(const std::string& path, const LoadOptions& options,
                     std::vector<std::string>* warnings);

// Applies a side-car's entries to the objects of one load, decoding each image once, and
// remembers which entries matched so the ones that matched nothing can be reported. Image
// paths must lie in the side-car's folder or the asset roots (after symlinks); each image is
// charged to `ledger` by its header before it is decoded, and again for each object's copy.
class SidecarApplier {
 public:
  SidecarApplier(Sidecar sidecar, const LoadOptions& options, MemoryLedger* ledger);

  // The "meshes" entries "*" then `mesh_name`, then the "materials" entries "*" then the
  // object's material name: a later entry overrides what an earlier one set.
  void apply(const std::string& mesh_name, SceneObject& obj);

  // One warning per entry that matched nothing in `file`.
  void warnUnused(const std::string& file, std::vector<std::string>* warnings) const;

 private:
  const Image& loadImage(const std::string& relative, const std::string& what, bool flip_y);
  void applyEntry(const SidecarEntry& e, const std::string& what, SceneObject& obj);

  Sidecar sidecar_;
  std::size_t max_file_bytes_;
  std::size_t max_image_pixels_;
  std::vector<std::string> allowed_folders_;
  MemoryLedger* ledger_;
  std::map<std::string, Image> images_;  // by path, "flipped:" prefixed when flipped
  std::set<std::string> used_keys_;      // "meshes/<name>", "materials/<name>"
};

}  // namespace skin::gltf
