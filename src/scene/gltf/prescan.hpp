// The pre-scan: what is checked on the raw bytes and JSON before tinygltf (or the loader)
// allocates anything by what the file declares: the GLB container, JSON nesting depth, the
// required extensions, accessor counts, buffer lengths and image buffer views.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/gltf/load_context.hpp"
#include "scene/gltf/memory_budget.hpp"

namespace skin::gltf {

constexpr int kMaxJsonDepth = 64;
constexpr int kMaxNodeDepth = 64;  // levels of the node hierarchy below a scene's roots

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
  SceneDemand demand;
};

// Checks the file against ctx.options' limits and its URIs against the folders it may read
// (`base_dir` and the asset roots), and charges `ledger` with everything but the images'
// pixels (see "Memory budget" in gltf_loader.hpp); fails with ctx's file name.
Input prescan(const LoadContext& ctx, const std::uint8_t* data, std::size_t size,
              const std::string& base_dir, MemoryLedger& ledger);

}  // namespace skin::gltf
