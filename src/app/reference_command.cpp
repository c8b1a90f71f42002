#include "app/reference_command.hpp"

#include "app/cli_common.hpp"

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include <algorithm>
#include <map>
#include <memory>

#include "base/image_io.hpp"
#include "bench/bench_scatter.hpp"
#include "reference/image_metrics.hpp"
#include "reference/reference_renderer.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/input_error.hpp"

namespace skin {
namespace {

// An 8-bit PNG (or JPEG) as RGBA, row 0 at the top.
std::vector<std::uint8_t> readPngRgba8(const std::string& path, int* width, int* height) {
  DecodedImage image;
  std::string why;
  if (!readPngOrJpegFile(path, 4, &image, &why)) {
    throw BadOption("--compare " + path + ": cannot read as PNG (" + why + ")");
  }
  *width = image.width;
  *height = image.height;
  return std::move(image.pixels);
}

// "0.3", not std::to_string's "0.300000".
std::string mmText(double mm) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", mm);
  return text;
}

}  // namespace

void addReferenceOptions(CLI::App& command, ReferenceCommandOptions* o) {
  addSceneOptions(command, &o->scene_path, &o->sidecar);
  addSizeOption(command, &o->size, "800x480");
  command.add_option("--out", o->out, "Output PNG (sRGB, as the final pass writes)")
      ->default_str("reference.png");
  command.add_option(
      "--cache-dir", o->cache_dir,
      "Result cache folder (default: $XDG_CACHE_HOME/skin-es, else ~/.cache/skin-es)");
  command.add_flag("--no-cache", o->no_cache, "Neither read nor write the result cache");
  command
      .add_option("--spacing-mm", o->spacing_mm,
                  "Surface sample spacing of the diffusion gather in mm (default 0.3)")
      ->check(CLI::Range(0.01, 50.0));
  command.add_flag("--no-scatter", o->no_scatter,
                   "The profile as a delta: the same rays and specular, no light moved under the "
                   "skin (what a technique's scattering is measured against)");
  command.add_flag("--diffuse-only", o->diffuse_only,
                   "No specular: albedo times the diffuse light only");
  static const std::map<std::string, bool> kVisibility = {{"raycast", false}, {"gpu", true}};
  command
      .add_option("--visibility", o->gpu_visibility,
                  "Shadows of the shadow-casting light: raycast (exact), or gpu (the GPU's own "
                  "shadow map and PCF, read back from one frame of --board's --quality preset)")
      ->transform(CLI::CheckedTransformer(kVisibility, CLI::ignore_case))
      ->default_str("raycast");
  addBoardOption(command, &o->board);
  command.add_option("--quality", o->quality,
                     "Preset whose shadow map --visibility gpu reads (default: the board's)");
  command.add_option("--compare", o->compare,
                     "PNG of the same size (e.g. skinrender render --out) to measure against the "
                     "reference: RMSE, PSNR, max abs error and SSIM over the head's pixels");
}

ReferenceOptions referenceOptionsFor(const ReferenceCommandOptions& options) {
  const ImageSize size = options.size.value_or(kDefaultReferenceSize);
  ReferenceOptions ref;
  ref.width = size.width;
  ref.height = size.height;
  if (options.spacing_mm > 0.0) ref.sample_spacing_mm = options.spacing_mm;
  ref.cache_dir = options.cache_dir;
  ref.use_cache = !options.no_cache;
  ref.scatter = !options.no_scatter;
  ref.diffuse_only = options.diffuse_only;
  return ref;
}

namespace {

// One frame of the plain technique with the preset's shadow settings, on a headless context:
// its shadow map is what the GPU's lookups see, whatever the technique.
std::shared_ptr<const ShadowVisibilityMap> gpuVisibilityOf(const ReferenceCommandOptions& options,
                                                           const Scene& scene) {
  SetupRequest request;
  request.board = options.board;
  BoardSetup setup = resolveBeforeContext(request);
  // The preset is checked before the context opens: a wrong name costs no GL start-up.
  const std::string preset = options.quality.empty() ? setup.board.default_preset : options.quality;
  const bool known = std::any_of(setup.board.presets.begin(), setup.board.presets.end(),
                                 [&](const QualityPreset& p) { return p.name == preset; });
  if (!known) {
    throw BadOption("--quality " + preset + ": board " + setup.board.name + " has no such preset");
  }
  const HeadlessContext gl = openHeadlessContext(setup.platform, /*verbose=*/false);
  printWarnings(fitBoardToContext(&setup.board, gl.caps));
  SettingsOverrides overrides;
  overrides.size = options.size.value_or(kDefaultReferenceSize);
  overrides.technique = Technique::kPlain;
  Renderer renderer(gl.caps, scene, resolveRenderSettings(setup.board, preset, overrides));
  renderer.renderFrame();
  std::shared_ptr<const ShadowVisibilityMap> map = gpuShadowVisibility(renderer);
  if (!map) {
    throw BadOption("--visibility gpu: preset " + preset + " renders no shadow map for this scene");
  }
  return map;
}

int referenceCommand(const ReferenceCommandOptions& options) {
  Scene scene = loadSceneOrDefault(options.scene_path, options.sidecar);
  const ImageSize size = options.size.value_or(kDefaultReferenceSize);
  // Read the image to compare first: a wrong size should not cost minutes of reference.
  std::vector<std::uint8_t> other;
  if (!options.compare.empty()) {
    int w = 0, h = 0;
    other = readPngRgba8(options.compare, &w, &h);
    if (w != size.width || h != size.height) {
      throw BadOption("--compare " + options.compare + ": " + std::to_string(w) + "x" +
                      std::to_string(h) + " differs from --size " + std::to_string(size.width) +
                      "x" + std::to_string(size.height));
    }
  }
  ReferenceOptions ref = referenceOptionsFor(options);
  if (options.gpu_visibility) ref.gpu_visibility = gpuVisibilityOf(options, scene);
  const ReferenceImage image = renderReference(scene, ref);
  for (const auto& w : image.warnings) std::cerr << "skinrender: warning: " << w << "\n";
  try {
    writePng(options.out, image.width, image.height, 4, image.srgb_rgba);
  } catch (const std::runtime_error& e) {
    throw BadOption(std::string("--out: ") + e.what());
  }
  std::cerr << "skinrender: wrote " << options.out << " (" << image.width << "x" << image.height
            << ", "
            << (ref.scatter ? std::to_string(image.surface_samples) + " surface samples at " +
                                  mmText(ref.sample_spacing_mm) + " mm"
                            : std::string("no scatter"))
            << (ref.diffuse_only ? ", diffuse only" : "")
            << (ref.gpu_visibility ? ", the GPU's shadow map" : "") << ", "
            << (image.from_cache ? "from the cache " + image.cache_path
                                 : "computed in " + std::to_string(image.compute_seconds) + " s")
            << ")\n";
  if (!other.empty()) {
    const ImageErrors e =
        compareImages(other, image.srgb_rgba, image.width, image.height, 4, image.mask);
    std::printf(
        "compare %s against the reference over %zu head pixels: RMSE %.3f, PSNR %.2f dB, "
        "max abs %.0f, PSNR r/g/b %.2f/%.2f/%.2f dB, SSIM r/g/b %.4f/%.4f/%.4f (8-bit sRGB "
        "levels)\n",
        options.compare.c_str(), e.pixels, e.rmse, e.psnr_db, e.max_abs_error, e.psnr_channel_db[0],
        e.psnr_channel_db[1], e.psnr_channel_db[2], e.ssim_channel[0], e.ssim_channel[1],
        e.ssim_channel[2]);
  }
  return 0;
}

}  // namespace

int runReferenceCommand(const ReferenceCommandOptions& options) {
  return reportFailures([&] { return referenceCommand(options); });
}

}  // namespace skin
