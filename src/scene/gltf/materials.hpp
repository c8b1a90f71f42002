// glTF materials → skin::Material, and the skin_role extras (see "Roles", "Materials" and
// "Kernel-size map" in gltf_loader.hpp).
#pragma once

#include <optional>
#include <string>

#include "scene/gltf/load_context.hpp"
#include "scene/scene.hpp"

namespace skin::gltf {

// Material `index` of ctx.model with its textures decoded; index -1 is the default material.
Material convertMaterial(LoadContext& ctx, int index);

// extras {"skin_role": ...} of a mesh's or material's JSON (null: none); fails naming `what`
// on a value other than "skin", "hair" or "opaque".
std::optional<MeshRole> roleFromExtras(const LoadContext& ctx, const json* object,
                                       const std::string& what);

}  // namespace skin::gltf
