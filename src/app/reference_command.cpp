#include "app/reference_command.hpp"

#include "app/cli_common.hpp"

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "base/image_io.hpp"
#include "reference/image_metrics.hpp"
#include "reference/reference_renderer.hpp"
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
  command.add_option("--compare", o->compare,
                     "PNG of the same size (e.g. skinrender render --out) to measure against the "
                     "reference: RMSE, PSNR, max abs error and SSIM over the head's pixels");
}

namespace {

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
  ReferenceOptions ref;
  ref.width = size.width;
  ref.height = size.height;
  if (options.spacing_mm > 0.0) ref.sample_spacing_mm = options.spacing_mm;
  ref.cache_dir = options.cache_dir;
  ref.use_cache = !options.no_cache;
  const ReferenceImage image = renderReference(scene, ref);
  for (const auto& w : image.warnings) std::cerr << "skinrender: warning: " << w << "\n";
  try {
    writePng(options.out, image.width, image.height, 4, image.srgb_rgba);
  } catch (const std::runtime_error& e) {
    throw BadOption(std::string("--out: ") + e.what());
  }
  std::cerr << "skinrender: wrote " << options.out << " (" << image.width << "x" << image.height
            << ", " << image.surface_samples << " surface samples at " << ref.sample_spacing_mm
            << " mm, "
            << (image.from_cache ? "from the cache " + image.cache_path
                                 : "computed in " + std::to_string(image.compute_seconds) + " s")
            << ")\n";
  if (!other.empty()) {
    const ImageErrors e =
        compareImages(other, image.srgb_rgba, image.width, image.height, 4, image.mask);
    std::printf(
        "compare %s against the reference over %zu head pixels: RMSE %.3f, PSNR %.2f dB, "
        "max abs %.0f, SSIM %.4f (8-bit sRGB levels)\n",
        options.compare.c_str(), e.pixels, e.rmse, e.psnr_db, e.max_abs_error, e.ssim);
  }
  return 0;
}

}  // namespace

int runReferenceCommand(const ReferenceCommandOptions& options) {
  return reportFailures([&] { return referenceCommand(options); });
}

}  // namespace skin
