// What a skin::api::Scene holds: the internal scene, shared by every copy (read-only).
#pragma once

#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "skin/skin.hpp"

namespace skin::api {

struct Scene::Data {
  skin::Scene scene;
  std::vector<std::string> warnings;
};

}  // namespace skin::api
