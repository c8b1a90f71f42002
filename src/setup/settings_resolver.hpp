// From what the user and the board ask for to what the renderer gets: the scene to show and what
// the live context can do.
#pragma once

#include <string>

#include "config/board_config.hpp"
#include "gl/capabilities.hpp"
#include "scene/scene.hpp"

namespace skin {

// What fitBoardToLimits needs to know of this context.
GpuLimits gpuLimitsOf(const GlCapabilities& caps);

// The built-in head when `path` is empty, else the glTF file (with its side-car); the loader's
// warnings go to stderr, one line each. Throws InputError for a bad file.
Scene loadSceneOrDefault(const std::string& path, const std::string& sidecar);

}  // namespace skin
