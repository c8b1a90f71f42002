// The memory a load will cost, summed item by item before the items are allocated, against
// LoadOptions::memory_budget_bytes (see "Memory budget" in gltf_loader.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/gltf/load_context.hpp"

namespace skin::gltf {

// Sums are 64-bit and saturate: a sum that would wrap is over any budget.
class MemoryLedger {
 public:
  MemoryLedger(std::string file, std::size_t budget_bytes);

  // Records an item; `what` names it in the message when it is the largest.
  void add(const std::string& what, std::uint64_t bytes);
  // Throws InputError ("<file>: ... over the memory budget ...") when the sum is over.
  void check() const;
  void charge(const std::string& what, std::uint64_t bytes) {
    add(what, bytes);
    check();
  }
  std::uint64_t totalBytes() const { return total_bytes_; }
  std::size_t budgetBytes() const { return budget_bytes_; }

 private:
  std::string file_;
  std::size_t budget_bytes_;
  std::uint64_t total_bytes_ = 0;
  std::string largest_what_;
  std::uint64_t largest_bytes_ = 0;
};

// "12.3 MB" (MiB, one decimal) for messages.
std::string megabytes(std::uint64_t bytes);

// Bytes of the JSON text inside strings and outside them (the two cost differently parsed).
struct JsonTextShape {
  std::uint64_t string_bytes = 0;
  std::uint64_t other_bytes = 0;
};
JsonTextShape jsonTextShape(const char* text, std::size_t size);

// The JSON's cost as our tree and tinygltf's (see "Memory budget").
std::uint64_t parsedJsonBytes(const JsonTextShape& shape);

// What the pre-scan found the scene will hold, for the stages after it.
struct SceneDemand {
  // Per image: how many decoded copies it will have (tinygltf's, then one per material and per
  // object holding it); 0 when no used material references it, so it is not decoded.
  std::vector<std::uint32_t> image_copies;
};

// Walks the node tree on the JSON (iteratively; refusing the caps above), then adds every
// item but the images' pixels to `ledger`, and checks it.
SceneDemand chargeScene(const LoadContext& ctx, const json& doc, MemoryLedger& ledger);

}  // namespace skin::gltf
