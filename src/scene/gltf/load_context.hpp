// What the stages of one glTF load share (gltf_loader.cpp runs them in order: prescan,
// tinygltf, scene_builder): the input's name for messages, the options, the parsed model, the
// raw JSON for what tinygltf does not keep (extras, extensions it does not know), and the
// warnings so far.
#pragma once

#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "scene/gltf_loader.hpp"

namespace skin::gltf {

using json = nlohmann::json;

struct LoadContext {
  std::string file;  // names the input in every message
  LoadOptions options;
  tinygltf::Model model;
  json doc;
  std::vector<std::string> warnings;

  // "<file>: <what>", the form gltf_loader.hpp promises.
  [[noreturn]] void fail(const std::string& what) const { throw InputError(file + ": " + what); }
  void warn(const std::string& what) { warnings.push_back(file + ": " + what); }

  // doc[key][index] when that is an object, else null.
  const json* docEntry(const char* key, int index) const {
    const auto array = doc.find(key);
    if (array == doc.end() || !array->is_array() || index < 0 ||
        static_cast<std::size_t>(index) >= array->size()) {
      return nullptr;
    }
    const json& m = (*array)[static_cast<std::size_t>(index)];
    return m.is_object() ? &m : nullptr;
  }
};

// object[key]; null when `object` is null, not an object, or has no such key.
inline const json* member(const json* object, const char* key) {
  if (!object || !object->is_object()) return nullptr;
  const auto it = object->find(key);
  return it == object->end() ? nullptr : &*it;
}

}  // namespace skin::gltf
