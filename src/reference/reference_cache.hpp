// The reference's result on disk: one small binary file per input hash, written to a temporary
// name and renamed into place so a reader never sees half a file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "reference/reference_renderer.hpp"

namespace skin {

// FNV-1a, 64 bit (Fowler, Noll, Vo): simple, stable across runs and platforms' compilers.
class Fnv1a64 {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= p[i];
      hash_ *= 0x100000001b3ull;
    }
  }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof(T));
  }
  std::uint64_t digest() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

std::string referenceCachePath(const std::string& dir, std::uint64_t key, int width, int height);
// True when `path` holds a complete result for `key`; fills `image` (not seconds/from_cache).
bool loadCachedReference(const std::string& path, std::uint64_t key, ReferenceImage* image);
// Returns an empty string, or one line saying what failed.
std::string storeCachedReference(const std::string& path, const ReferenceImage& image);

}  // namespace skin
