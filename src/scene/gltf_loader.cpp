// The loader's entry points: they run the stages in scene/gltf/ in order (side-car, pre-scan,
// tinygltf, scene building), each failing with an InputError naming the file.
#include "scene/gltf_loader.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <utility>

#include "scene/gltf/file_io.hpp"
#include "scene/gltf/load_context.hpp"
#include "scene/gltf/memory_budget.hpp"
#include "scene/gltf/prescan.hpp"
#include "scene/gltf/scene_builder.hpp"
#include "scene/gltf/sidecar.hpp"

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

LoadDefaults& mutableLoadDefaults() {
  static LoadDefaults defaults;
  return defaults;
}

}  // namespace

void setLoadDefaults(LoadDefaults defaults) {
  mutableLoadDefaults() = std::move(defaults);
}

const LoadDefaults& loadDefaults() {
  return mutableLoadDefaults();
}

std::optional<std::size_t> memTotalQuarterBytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key, unit;
  std::uint64_t kib = 0;
  while (meminfo >> key >> kib >> unit) {
    if (key == "MemTotal:" && unit == "kB" && kib > 0) {
      const std::uint64_t quarter = kib / 4 * 1024;
      return static_cast<std::size_t>(
          std::min<std::uint64_t>(quarter, std::numeric_limits<std::size_t>::max() / 2));
    }
  }
  return std::nullopt;
}

std::size_t defaultMemoryBudgetBytes() {
  if (loadDefaults().memory_budget_bytes > 0) return loadDefaults().memory_budget_bytes;
  static const std::size_t from_meminfo =
      memTotalQuarterBytes().value_or(kFallbackMemoryBudgetBytes);
  return from_meminfo;
}

namespace {

LoadResult loadImpl(const std::uint8_t* data, std::size_t size, const std::string& name,
                    const std::string& base_dir, const std::string& sidecar_path,
                    const LoadOptions& options) {
  gltf::LoadContext ctx;
  ctx.file = name;
  ctx.options = options;
  gltf::Sidecar sidecar;
  if (!sidecar_path.empty()) sidecar = gltf::parseSidecar(sidecar_path, options, &ctx.warnings);
  gltf::MemoryLedger ledger(name, options.memory_budget_bytes);
  gltf::Input input = gltf::prescan(ctx, data, size, base_dir, ledger);
  gltf::parseWithTinygltf(ctx, data, size, input.is_glb, base_dir, input.demand, ledger);
  ctx.doc = std::move(input.doc);
  gltf::SidecarApplier applier(std::move(sidecar), options, &ledger);
  LoadResult result;
  result.scene = gltf::buildScene(ctx, applier);
  result.warnings = std::move(ctx.warnings);
  return result;
}

}  // namespace

LoadResult loadGltfScene(const std::string& path, const LoadOptions& options) {
  std::vector<std::uint8_t> bytes;
  std::string why;
  if (!gltf::readFileCapped(path, options.max_file_bytes, &bytes, &why)) {
    throw InputError(path + ": cannot open (" + why + ")");
  }
  std::string sidecar = options.sidecar_path;
  if (sidecar.empty() && options.use_sidecar) {
    for (const std::string& candidate :
         {path + ".skin.json", gltf::dirName(path) + "/" + gltf::stemOf(path) + ".skin.json"}) {
      if (gltf::isFile(candidate)) {
        sidecar = candidate;
        break;
      }
    }
  }
  if (!options.use_sidecar) sidecar.clear();
  return loadImpl(bytes.data(), bytes.size(), path, gltf::dirName(path), sidecar, options);
}

LoadResult loadGltfSceneFromMemory(const std::uint8_t* data, std::size_t size,
                                   const std::string& display_name, const std::string& base_dir,
                                   const LoadOptions& options) {
  return loadImpl(data, size, display_name, base_dir,
                  options.use_sidecar ? options.sidecar_path : std::string(), options);
}

}  // namespace skin
