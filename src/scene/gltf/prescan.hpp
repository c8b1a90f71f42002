// The pre-scan: what is checked on the raw bytes and JSON before tinygltf (or the loader)
// allocates anything by what the file declares: the GLB container, JSON nesting depth, the
// required extensions, accessor counts, buffer lengths and image buffer views.
#pragma once

#include <cstddef>
#include <cstdint>

#include "scene/gltf/load_context.hpp"

namespace skin::gltf {

constexpr int kMaxJsonDepth = 64;

// Deepest nesting of objects and arrays in JSON text. tinygltf converts JSON into its Value
// tree recursively; a deep document would overflow the stack there, so the depth is checked
// on the raw text first.
int jsonDepth(const char* text, std::size_t size);

struct Input {
  bool is_glb = false;
  const char* json_text = nullptr;
  std::size_t json_size = 0;
  std::size_t bin_size = 0;  // GLB BIN chunk, 0 when absent
  json doc;
};

// Checks the file against ctx.options' limits; fails with ctx's file name.
Input prescan(const LoadContext& ctx, const std::uint8_t* data, std::size_t size);

}  // namespace skin::gltf
