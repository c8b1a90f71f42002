// libFuzzer target: any byte string given to the glTF loader either loads or throws
// skin::InputError. Anything else (a crash, a sanitizer report, another exception, a hang
// or a huge allocation) is a bug.
#include <cstddef>
#include <cstdint>

#include "scene/gltf_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  skin::LoadOptions options;
  options.allow_external_files = false;  // never read the disk
  options.use_sidecar = false;
  options.max_image_pixels = 1u << 20;
  options.max_vertices = 1u << 20;
  options.max_accessor_count = 1u << 22;
  try {
    skin::loadGltfSceneFromMemory(data, size, "fuzz.glb", "/nonexistent", options);
  } catch (const skin::InputError&) {
  }
  return 0;
}
