// The loader's file access, held to LoadOptions' limits: whole-file reads capped before they
// allocate, and tinygltf run with file-system and image callbacks that keep it to the same
// limits (no shell expansion of URIs, no writes, no external files when they are disabled).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/gltf/load_context.hpp"
#include "scene/gltf/memory_budget.hpp"

namespace skin::gltf {

// A multi-line message (tinygltf's, nlohmann's) as one line: its non-empty lines joined by "; ".
std::string oneLine(const std::string& text);

std::string dirName(const std::string& path);  // "." when there is no '/'
std::string stemOf(const std::string& path);   // the file name without its last extension
bool isFile(const std::string& path);          // a regular file

// Reads a whole file, refusing sizes over `max_bytes` before allocating. On failure `why`
// says what went wrong (strerror, "not a regular file", the size over the limit).
bool readFileCapped(const std::string& path, std::size_t max_bytes, std::vector<std::uint8_t>* out,
                    std::string* why);

// stb grows its PNG data buffer to each chunk's declared length before reading it, so a
// 100-byte PNG can make it allocate gigabytes: true when every chunk fits in `size` bytes (or
// the data is not a PNG at all).
bool pngChunksFit(const unsigned char* bytes, std::size_t size);

// Parses the pre-scanned bytes (GLB when `is_glb`, else JSON text) into ctx.model, external
// URIs resolved against `base_dir` and read only inside it and the asset roots; tinygltf's
// warnings become ctx's, its error a failure. Each image is charged to `ledger` by its header
// (times demand's copies) before it is decoded; images demand gives no copies stay undecoded.
void parseWithTinygltf(LoadContext& ctx, const std::uint8_t* data, std::size_t size, bool is_glb,
                       const std::string& base_dir, const SceneDemand& demand,
                       MemoryLedger& ledger);

}  // namespace skin::gltf
