// skin::api::Scene and Error: the loader and the built-in head behind the public types.
#include <utility>

#include "api/api_scene.hpp"
#include "api/error_mapping.hpp"
#include "scene/default_head.hpp"
#include "scene/gltf_loader.hpp"
#include "skin/skin.hpp"

namespace skin::api {

const char* versionString() noexcept {
  return SKIN_ES_VERSION;
}

Error::Error(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}

Scene::Scene(std::shared_ptr<const Data> data) : data_(std::move(data)) {}

Scene Scene::builtinHead() {
  return translateErrors("the built-in head", [] {
    auto data = std::make_shared<Data>();
    data->scene = makeDefaultHeadScene();
    return Scene(std::move(data));
  });
}

Scene Scene::load(const std::string& path, const LoadOptions& options) {
  return translateErrors(path, [&] {
    skin::LoadOptions load;
    load.sidecar_path = options.sidecar_path;
    load.asset_roots = options.asset_roots;
    if (options.memory_budget_bytes != 0) {
      load.memory_budget_bytes =
          static_cast<std::size_t>(std::min<std::uint64_t>(options.memory_budget_bytes, SIZE_MAX));
    }
    load.strict = options.strict;
    LoadResult loaded = loadGltfScene(path, load);
    auto data = std::make_shared<Data>();
    data->scene = std::move(loaded.scene);
    data->warnings = std::move(loaded.warnings);
    return Scene(std::move(data));
  });
}

const std::string& Scene::name() const {
  return data_->scene.name;
}
std::size_t Scene::objectCount() const {
  return data_->scene.objects.size();
}
const std::vector<std::string>& Scene::warnings() const {
  return data_->warnings;
}

}  // namespace skin::api
