// Board config files (board_configs/*.json): what a board's GPU can do, its named quality
// presets and the wiring of its GPIO quality switch. Parsed with nlohmann-json and checked
// against a fixed schema; board_configs/README.md documents every key.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/config_error.hpp"
#include "config/render_settings.hpp"

namespace skin {

enum class EglPlatformPreference { kAuto, kEgl, kOsmesa };
const char* eglPlatformPreferenceName(EglPlatformPreference p);

// Distance LOD: beyond medium_distance_m the blur runs medium_blur_passes; beyond
// far_distance_m the previous light map is reused. hysteresis is the fraction of a threshold the
// camera must move back past before the cheaper level is left, so LOD does not flicker.
struct LodThresholds {
  float medium_distance_m = 0.0f;
  float far_distance_m = 0.0f;
  int medium_blur_passes = 0;
  float hysteresis = 0.0f;
};

struct QualityPreset {
  std::string name;
  int light_map_size = 0;  // texels per side, power of two
  int blur_passes = 0;
  int poisson_taps = 0;     // taps on the disc, the centre tap not counted
  int shadow_map_size = 0;  // texels per side, power of two
  bool hair_shadows = false;
  bool dilation = false;
  LodThresholds lod;
};

enum class GpioBias { kAsIs, kDisabled, kPullUp, kPullDown };
const char* gpioBiasName(GpioBias b);

// One switch line: by offset on `chip`, or by line name as `gpiofind` resolves it.
struct GpioLineRef {
  bool by_name = false;
  unsigned offset = 0;
  std::string name;
  std::string describe() const;  // "17" or "\"QUALITY0\""
};

// Lines form a selector: lines[0] is bit 0, lines[1] bit 1 (values are logical, after
// active_low). positions[value] names the preset that switch position selects.
struct QualitySwitchWiring {
  bool enabled = false;  // false when the board file has no quality_switch or disables it
  std::string chip;      // name, path, number or label (gpiod_chip_open_lookup); may be empty
                         // when every line is given by name
  std::vector<GpioLineRef> lines;
  bool active_low = false;
  GpioBias bias = GpioBias::kAsIs;
  int debounce_ms = 20;
  std::vector<std::string> positions;
};

// Which values were measured on the board and which were taken from datasheets or driver
// sources. Entries are key paths as in error messages ("presets.high.light_map_size";
// "presets.*.blur_passes" covers every preset); each is checked to name a real key.
struct ConfigProvenance {
  std::vector<std::string> verified;
  std::vector<std::string> datasheet;
  std::vector<std::string> estimated;  // chosen by estimate: neither measured nor published
  std::vector<std::string> sources;    // free text: the documents and drivers the values came from
  std::string notes;
};

// What a kiosk shows instead of the built-in head (the optional keys scene, sidecar and
// asset_roots). In a board read from a file (loadBoardConfig) relative paths are already joined
// to the folder of the board file's path as given (not its symlink target); a parsed text keeps
// them as written. Shipped boards name no scene.
inline constexpr std::size_t kMaxBoardAssetRoots = 16;
struct BoardScene {
  std::string path;                      // "" = the built-in head; "builtin:..." is not a path
  std::string sidecar;                   // "" = the loader looks next to the scene
  std::vector<std::string> asset_roots;  // added to the loader's, as --asset-root adds them
};

struct BoardConfig {
  std::string source;  // the file (or "board_configs/<name>.json (built in)") it came from
  std::string name;
  std::string description;
  EglPlatformPreference egl_platform = EglPlatformPreference::kAuto;
  int output_width = 0;
  int output_height = 0;
  LightMapFormatPreference light_map_format = LightMapFormatPreference::kAuto;
  int max_light_map_size = 0;
  int target_fps = 0;
  int msaa_samples = 1;  // of the final pass; 1, 2, 4, 8 or 16 (optional key, default 1)
  std::vector<QualityPreset> presets;  // in file order (cheapest first by convention)
  std::string default_preset;
  QualitySwitchWiring quality_switch;
  ConfigProvenance provenance;
  BoardScene scene;

  // The named preset; throws ConfigError naming the board and the presets it has.
  const QualityPreset& preset(const std::string& preset_name) const;
  std::vector<std::string> presetNames() const;  // in file order
};

// A board file is re-read on every SIGHUP by a kiosk that must not stop, so what a file can
// cost is capped before it is read: the shipped files are about 3 KiB and nest 4 levels deep.
inline constexpr std::size_t kMaxBoardFileBytes = std::size_t{1} << 20;  // 1 MiB
inline constexpr int kMaxBoardJsonDepth = 32;  // arrays and objects inside one another

// Parses and validates; `source_name` is used in every error message.
BoardConfig parseBoardConfig(const std::string& json_text, const std::string& source_name);
// Resolves symlinks, then reads only a regular file (a FIFO, device, directory or socket is
// refused by kind, and nothing blocks) of at most kMaxBoardFileBytes, also while it is read.
// The scene's relative paths are joined to the folder of `path` (see BoardScene).
BoardConfig loadBoardConfig(const std::string& path);

// Board-wide values (output size, light-map format) and then the preset's values.
void applyBoard(const BoardConfig& board, RenderSettings* settings);
void applyPreset(const QualityPreset& preset, RenderSettings* settings);

// What the live GL context can do; filled by the renderer after context creation.
struct GpuLimits {
  int max_texture_size = 0;           // GL_MAX_TEXTURE_SIZE
  bool float_render_targets = false;  // RGBA16F is colour-renderable (EXT_color_buffer_*float)
  std::string renderer;               // GL_RENDERER, for the warnings
  // GL_MAX_SAMPLES (0: unknown, msaa_samples is not fitted) and the sample counts the final
  // image's RGBA8 colour renderbuffer supports, ascending.
  int max_samples = 0;
  std::vector<int> color_sample_counts;
};

// Lowers what this GPU cannot run. Returns one warning line per change, saying what changed and
// why; an empty vector means the preset runs as the file says.
std::vector<std::string> fitPresetToLimits(QualityPreset* preset, const GpuLimits& limits);
// The board-wide values (light-map format, max_light_map_size, msaa_samples) and then every
// preset.
std::vector<std::string> fitBoardToLimits(BoardConfig* board, const GpuLimits& limits);
// Why a sample count was lowered, for the warnings: "RGBA8 renderbuffers take 4 samples
// (GL_MAX_SAMPLES 4)".
std::string sampleCountsText(const GpuLimits& limits);

}  // namespace skin
