#include "setup/settings_resolver.hpp"

#include <cstdio>
#include <iostream>

#include "config/board_catalog.hpp"
#include "scene/default_head.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/input_error.hpp"
#include "scene/slab_scene.hpp"
#include "setup/bad_option.hpp"

namespace skin {

bool parseImageSize(const std::string& text, ImageSize* size) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 1 || h < 1 || w > 16384 || h > 16384) {
    return false;
  }
  *size = {w, h};
  return true;
}

int frameRateHzOf(const BoardConfig& board) {
  return board.target_fps > 0 ? board.target_fps : kDefaultFrameRateHz;
}

BoardConfig loadBoard(const std::string& name_or_file, const QualityRequest& quality) {
  BoardConfig board = resolveBoardConfig(name_or_file);
  if (!quality.preset.empty()) board.preset(quality.preset);  // throws naming the presets
  return board;
}

PlatformChoice platformFor(const BoardConfig& board, std::optional<PlatformChoice> requested) {
  if (requested) return *requested;
  switch (board.egl_platform) {
    case EglPlatformPreference::kEgl:
      return PlatformChoice::kEgl;
    case EglPlatformPreference::kOsmesa:
      return PlatformChoice::kOsMesa;
    case EglPlatformPreference::kAuto:
      break;
  }
  return PlatformChoice::kAuto;
}

BoardSetup resolveBeforeContext(const SetupRequest& request) {
  BoardSetup setup;
  setup.board = loadBoard(request.board, request.quality);
  setup.platform = platformFor(setup.board, request.platform);
  return setup;
}

GpuLimits gpuLimitsOf(const GlCapabilities& caps) {
  GpuLimits limits;
  limits.max_texture_size = caps.max_texture_size;
  limits.float_render_targets = caps.half_float_render_targets;
  limits.renderer = caps.renderer;
  limits.max_samples = caps.max_samples;
  limits.color_sample_counts = caps.rgba8_sample_counts;
  return limits;
}

std::vector<std::string> fitBoardToContext(BoardConfig* board, const GlCapabilities& caps) {
  return fitBoardToLimits(board, gpuLimitsOf(caps));
}

RenderSettings resolveRenderSettings(const BoardConfig& board, const std::string& preset_name,
                                     const SettingsOverrides& overrides) {
  RenderSettings s;
  applyBoard(board, &s);
  applyPreset(board.preset(preset_name), &s);
  const SettingsOverrides& o = overrides;
  if (o.technique) s.technique = *o.technique;
  if (o.size) {
    s.width = o.size->width;
    s.height = o.size->height;
  }
  if (o.light_map_size) s.light_map_size = *o.light_map_size;
  if (o.light_map_format) s.light_map_format = *o.light_map_format;
  if (o.blur_passes) s.blur_passes = *o.blur_passes;
  if (o.poisson_taps) s.poisson_taps = *o.poisson_taps;
  if (o.shadow_map_size) s.shadow_map_size = *o.shadow_map_size;
  if (o.dilation) s.dilation = *o.dilation;
  if (o.blur_radius_scale) s.blur_radius_scale = *o.blur_radius_scale;
  if (o.cull) s.cull = *o.cull;
  if (o.msaa_samples) s.msaa_samples = *o.msaa_samples;
  if (o.diffuse_only) s.diffuse_only = *o.diffuse_only;
  return s;
}

void checkSettingsFitContext(const RenderSettings& settings, const GlCapabilities& caps) {
  if (settings.light_map_size > caps.max_texture_size) {
    throw BadOption("--lightmap " + std::to_string(settings.light_map_size) +
                    ": larger than this context's GL_MAX_TEXTURE_SIZE " +
                    std::to_string(caps.max_texture_size));
  }
  if (settings.shadow_map_size > caps.max_texture_size) {
    throw BadOption("--shadow-map " + std::to_string(settings.shadow_map_size) +
                    ": larger than GL_MAX_TEXTURE_SIZE " + std::to_string(caps.max_texture_size));
  }
  if (settings.width > caps.max_renderbuffer_size || settings.height > caps.max_renderbuffer_size) {
    throw BadOption("--size " + std::to_string(settings.width) + "x" +
                    std::to_string(settings.height) + ": larger than GL_MAX_RENDERBUFFER_SIZE " +
                    std::to_string(caps.max_renderbuffer_size));
  }
}

std::vector<std::string> fitSettingsToContext(RenderSettings* settings,
                                              const GlCapabilities& caps) {
  std::vector<std::string> warnings;
  const int fitted = fitMsaaSamples(settings->msaa_samples, caps.rgba8_sample_counts);
  if (fitted != settings->msaa_samples) {
    warnings.push_back("--msaa " + std::to_string(settings->msaa_samples) + " lowered to " +
                       std::to_string(fitted) + ": " + sampleCountsText(gpuLimitsOf(caps)) +
                       " on \"" + caps.renderer + "\"");
    settings->msaa_samples = fitted;
  }
  return warnings;
}

ContextSetup resolveForContext(BoardSetup before, const SetupRequest& request,
                               const GlCapabilities& caps, const SimulatedClock* script_clock) {
  BoardConfig board = std::move(before.board);
  std::vector<std::string> warnings = fitBoardToContext(&board, caps);
  QualitySelection quality = openQualitySelection(board, request.quality, script_clock);
  for (std::string& w : quality.takeWarnings()) warnings.push_back(std::move(w));
  RenderSettings settings = resolveRenderSettings(board, quality.preset(), request.overrides);
  for (std::string& w : fitSettingsToContext(&settings, caps)) warnings.push_back(std::move(w));
  return {std::move(board), std::move(quality), settings, std::move(warnings)};
}

Scene loadSceneOrDefault(const std::string& path, const std::string& sidecar) {
  if (path.empty()) return makeDefaultHeadScene();
  // "builtin:" names a scene made in code; no file of that name is looked for.
  const std::string builtin_prefix = "builtin:";
  if (path.compare(0, builtin_prefix.size(), builtin_prefix) == 0) {
    const std::string name = path.substr(builtin_prefix.size());
    if (!sidecar.empty()) {
      throw InputError("--sidecar " + sidecar + ": side-cars apply to glTF files, not to " + path);
    }
    if (name == "head") return makeDefaultHeadScene();
    if (name == "slab") return makeSlabScene();
    throw InputError("--scene " + path + ": no such built-in scene (builtin:head, builtin:slab)");
  }
  LoadOptions load_options;
  load_options.sidecar_path = sidecar;
  LoadResult loaded = loadGltfScene(path, load_options);
  for (const auto& w : loaded.warnings) std::cerr << "skinrender: warning: " << w << "\n";
  return std::move(loaded.scene);
}

}  // namespace skin
