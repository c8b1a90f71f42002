// Start-up probe for scripts/measure_startup.sh while `skinrender render` lacks
// --program-cache: one process = one start-up (context, built-in head, a Renderer, one frame),
// with the program-binary cache in DIR or off, and one line of what it took.
//   startup_probe egl|osmesa [DIR]
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "gl/program_binary_cache.hpp"
#include "platform/gl_context.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: startup_probe egl|osmesa [PROGRAM_CACHE_DIR]\n");
    return 2;
  }
  skin::PlatformChoice platform = skin::PlatformChoice::kEgl;
  if (!skin::parsePlatformChoice(argv[1], &platform)) {
    std::fprintf(stderr, "startup_probe: unknown platform '%s'\n", argv[1]);
    return 2;
  }
  if (argc == 3) skin::ProgramBinaryCache::configure(std::filesystem::path(argv[2]));
  try {
    const auto start = Clock::now();
    std::vector<std::string> attempts;
    auto context = skin::createHeadlessContext(platform, &attempts);
    const skin::GlCapabilities caps = skin::detectCapabilities(*context);
    const auto context_made = Clock::now();
    const skin::Scene head = skin::makeDefaultHeadScene();
    const auto scene_made = Clock::now();
    skin::RenderSettings settings;
    settings.width = 64;
    settings.height = 64;
    skin::Renderer renderer(caps, head, settings);
    renderer.renderFrame();
    const auto frame_done = Clock::now();
    const skin::ProgramBinaryCacheStats stats = skin::ProgramBinaryCache::stats();
    std::printf(
        "renderer=%s\tformats=%zu\thits=%d\tmisses=%d\tstores=%d\tcontext_ms=%.1f\t"
        "scene_ms=%.1f\trenderer_and_frame_ms=%.1f\n",
        caps.renderer.c_str(), skin::ProgramBinaryCache::supportedFormats().size(), stats.hits,
        stats.misses, stats.stores, ms(start, context_made), ms(context_made, scene_made),
        ms(scene_made, frame_done));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "startup_probe: %s\n", e.what());
    return 1;
  }
}
