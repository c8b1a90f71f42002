// From what the user and the board ask for to what the renderer gets, in one place for every
// command: board -> preset (the switch position or --quality) -> command-line overrides -> the
// live context's limits. Two steps, because the platform must be chosen before a context
// exists and the limits are known only after:
//   1. resolveBeforeContext: the board (checked against --quality) and the platform;
//   2. resolveForContext: the board fitted to the context, the quality selection, the settings.
// Commands that keep a board across contexts (the kiosk rebuilds its context after a GL error)
// call the pieces each step is made of.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/board_config.hpp"
#include "config/render_settings.hpp"
#include "control/scripted_line_source.hpp"
#include "gl/capabilities.hpp"
#include "platform/gl_context.hpp"
#include "scene/scene.hpp"
#include "setup/quality_selection.hpp"

namespace skin {

struct ImageSize {
  int width = 0;
  int height = 0;
};
// "800x480" (or "800X480"), each side in 1..16384: the one WxH parser (--size, --output kms@WxH).
bool parseImageSize(const std::string& text, ImageSize* size);

// What the command line sets explicitly; it wins over the preset and the board. Unset fields
// keep the board's and the preset's values (or RenderSettings' defaults where neither has one).
struct SettingsOverrides {
  std::optional<Technique> technique;
  std::optional<ImageSize> size;
  std::optional<int> light_map_size;
  std::optional<LightMapFormatPreference> light_map_format;
  std::optional<int> blur_passes;
  std::optional<int> poisson_taps;
  std::optional<int> shadow_map_size;
  std::optional<bool> dilation;
  std::optional<float> blur_radius_scale;
  std::optional<bool> cull;
  std::optional<int> msaa_samples;   // --msaa: 1, 2, 4, 8 or 16
  std::optional<bool> diffuse_only;  // --diffuse-only: no specular (measurement)
};

// Everything a command asks of the resolver.
struct SetupRequest {
  std::string board = "generic-mesa";      // a shipped board's name or a board file
  QualityRequest quality;                  // --quality, --gpio-script
  std::optional<PlatformChoice> platform;  // --platform; unset: the board's egl_platform
  SettingsOverrides overrides;
};

// The frame rate a board's frame clock runs at (frame n is n / rate seconds into a run): its
// target_fps, or kDefaultFrameRateHz for a board that has none (one built in code; every board
// file must give one).
constexpr int kDefaultFrameRateHz = 30;
int frameRateHzOf(const BoardConfig& board);

// --- Step 1: before a context exists --------------------------------------------------------

// The board by shipped name or file; throws ConfigError for a bad file and for a --quality the
// board has no preset for (naming the presets it has), so bad input fails before any GL.
BoardConfig loadBoard(const std::string& name_or_file, const QualityRequest& quality);
// --platform when given, else the board's egl_platform.
PlatformChoice platformFor(const BoardConfig& board, std::optional<PlatformChoice> requested);

struct BoardSetup {
  BoardConfig board;  // as its file says; resolveForContext fits it to the context
  PlatformChoice platform = PlatformChoice::kAuto;
};
BoardSetup resolveBeforeContext(const SetupRequest& request);

// --- Step 2: with the context current -------------------------------------------------------

// What fitBoardToLimits needs to know of this context.
GpuLimits gpuLimitsOf(const GlCapabilities& caps);
// Lowers what the context cannot run (fitBoardToLimits); one warning line per change.
std::vector<std::string> fitBoardToContext(BoardConfig* board, const GlCapabilities& caps);

// Board, then the named preset, then the overrides: what the user typed always wins, and the
// frame plan never sees where a value came from.
RenderSettings resolveRenderSettings(const BoardConfig& board, const std::string& preset_name,
                                     const SettingsOverrides& overrides);

// An override the fitted board cannot lower: throws BadOption naming the option when a light
// map or shadow map exceeds GL_MAX_TEXTURE_SIZE or the size GL_MAX_RENDERBUFFER_SIZE.
void checkSettingsFitContext(const RenderSettings& settings, const GlCapabilities& caps);

// Lowers what an override asked beyond the context and the fitted board could not: --msaa
// above the sample counts the final image's colour renderbuffer takes (GL_MAX_SAMPLES and
// the format's own counts). One warning line per change.
std::vector<std::string> fitSettingsToContext(RenderSettings* settings, const GlCapabilities& caps);

struct ContextSetup {
  BoardConfig board;                  // fitted to the context
  QualitySelection quality;           // the preset in use and the switch that may change it
  RenderSettings settings;            // at quality.preset(), overrides applied, fitted
  std::vector<std::string> warnings;  // the fit's, the switch's, the settings', one line each
};
// `script_clock` drives a --gpio-script (the caller advances it with the frame clock) and must
// outlive the result. Throws BadOption for an unusable --gpio-script.
ContextSetup resolveForContext(BoardSetup before, const SetupRequest& request,
                               const GlCapabilities& caps, const SimulatedClock* script_clock);

// --- The scene ------------------------------------------------------------------------------

// The built-in head when `path` is empty or "builtin:head", the slab (scene/slab_scene.hpp) for
// "builtin:slab", else the glTF file (with its side-car); the loader's warnings go to stderr,
// one line each. "builtin:" is reserved: a file of that name is never looked for. Throws
// InputError for a bad file, an unknown built-in name and a side-car given with a built-in.
Scene loadSceneOrDefault(const std::string& path, const std::string& sidecar);

}  // namespace skin
