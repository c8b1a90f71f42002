// The scene: the default scene's node tree walked into objects (mesh × material × world
// transform, each with its role and the side-car applied), then the fix-ups the renderer
// relies on: light-map UVs in [0,1], unit normals and tangents, metres, a camera and lights
// (see "Geometry", "Light-map UVs", "Camera and lights" and "Units" in gltf_loader.hpp).
#pragma once

#include "scene/gltf/load_context.hpp"
#include "scene/gltf/sidecar.hpp"
#include "scene/scene.hpp"

namespace skin::gltf {

// Builds from ctx.model and ctx.doc; fails when nothing is left to render.
Scene buildScene(LoadContext& ctx, SidecarApplier& sidecar);

}  // namespace skin::gltf
