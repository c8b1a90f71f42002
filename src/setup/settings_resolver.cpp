#include "setup/settings_resolver.hpp"

#include <iostream>

#include "scene/default_head.hpp"
#include "scene/gltf_loader.hpp"

namespace skin {

GpuLimits gpuLimitsOf(const GlCapabilities& caps) {
  GpuLimits limits;
  limits.max_texture_size = caps.max_texture_size;
  limits.float_render_targets = caps.half_float_render_targets;
  limits.renderer = caps.renderer;
  return limits;
}

Scene loadSceneOrDefault(const std::string& path, const std::string& sidecar) {
  if (path.empty()) return makeDefaultHeadScene();
  LoadOptions load_options;
  load_options.sidecar_path = sidecar;
  LoadResult loaded = loadGltfScene(path, load_options);
  for (const auto& w : loaded.warnings) std::cerr << "skinrender: warning: " << w << "\n";
  return std::move(loaded.scene);
}

}  // namespace skin
