// libFuzzer target: any byte string given to the glTF loader either loads or throws
// skin::InputError. Anything else (a crash, a sanitizer report, another exception, a hang
// or a huge allocation) is a bug.
//
// The loader runs with its real limits (LoadOptions' defaults) and a memory budget of
// SKIN_FUZZ_BUDGET_MB (build_and_run.sh passes the same number to -rss_limit_mb and
// -malloc_limit_mb), so an input the budget lets through but that allocates more than it
// says is reported as a crash: the budget's estimate is what is being fuzzed.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "scene/gltf_loader.hpp"

namespace {

std::size_t budgetBytes() {
  const char* mb = std::getenv("SKIN_FUZZ_BUDGET_MB");
  const long value = mb ? std::atol(mb) : 0;
  return static_cast<std::size_t>(value > 0 ? value : 2048) << 20;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::size_t budget = budgetBytes();
  skin::LoadOptions options;
  options.allow_external_files = false;  // never read the disk
  options.use_sidecar = false;
  options.memory_budget_bytes = budget;
  try {
    skin::loadGltfSceneFromMemory(data, size, "fuzz.glb", "/nonexistent", options);
  } catch (const skin::InputError&) {
  }
  return 0;
}
