#include "config/board_config.hpp"

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "config/json_schema_reader.hpp"

namespace skin {

const char* eglPlatformPreferenceName(EglPlatformPreference p) {
  switch (p) {
    case EglPlatformPreference::kAuto:
      return "auto";
    case EglPlatformPreference::kEgl:
      return "egl";
    case EglPlatformPreference::kOsmesa:
      return "osmesa";
  }
  return "?";
}

const char* gpioBiasName(GpioBias b) {
  switch (b) {
    case GpioBias::kAsIs:
      return "as-is";
    case GpioBias::kDisabled:
      return "disabled";
    case GpioBias::kPullUp:
      return "pull-up";
    case GpioBias::kPullDown:
      return "pull-down";
  }
  return "?";
}

std::string GpioLineRef::describe() const {
  return by_name ? "\"" + name + "\"" : std::to_string(offset);
}

namespace {

// Ranges of the schema, shared by the checks and the messages (board_configs/README.md lists
// the same numbers).
constexpr int kMinMapSize = 64;
constexpr int kMaxLightMapSize = 8192;
constexpr int kMaxMaxLightMapSize = 16384;
constexpr int kMaxShadowMapSize = 8192;
constexpr int kMaxBlurPasses = 16;
constexpr int kMaxPoissonTaps = 64;
constexpr int kMaxOutputSize = 8192;
constexpr int kMaxTargetFps = 240;
constexpr int kMaxMsaaSamples = 16;
constexpr double kMaxDistanceM = 1000.0;
constexpr double kMaxHysteresis = 0.5;
constexpr int kMaxDebounceMs = 1000;
constexpr int kMaxLineOffset = 65535;
constexpr int kMaxSwitchLines = 2;

int floorPowerOfTwo(int v) {
  int p = 1;
  while (p <= v / 2) p *= 2;
  return p;
}

// Does a provenance entry ("presets.*.blur_passes", "output.width") name a key in the file?
bool pathExists(const Json& node, const std::vector<std::string>& parts, size_t i) {
  if (i == parts.size()) return true;
  if (!node.is_object()) return false;
  if (parts[i] == "*") {
    if (node.empty()) return false;
    for (const auto& item : node.items()) {
      if (!pathExists(item.value(), parts, i + 1)) return false;
    }
    return true;
  }
  auto it = node.find(parts[i]);
  return it != node.end() && pathExists(*it, parts, i + 1);
}

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream in(path);
  std::string part;
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

QualityPreset readPreset(const SchemaReader& r, const Json& j, const std::string& path,
                         const std::string& name, int max_light_map_size) {
  r.requireObject(j, path);
  r.checkKeys(j, path,
              {"light_map_size", "blur_passes", "poisson_taps", "shadow_map_size", "hair_shadows",
               "dilation", "lod"});
  QualityPreset p;
  p.name = name;
  p.light_map_size = r.getPowerOfTwo(j, path, "light_map_size", kMinMapSize, kMaxLightMapSize);
  if (p.light_map_size > max_light_map_size) {
    r.fail(SchemaReader::joinPath(path, "light_map_size"), std::to_string(p.light_map_size) +
                                                               " exceeds max_light_map_size " +
                                                               std::to_string(max_light_map_size));
  }
  p.blur_passes = r.getInt(j, path, "blur_passes", 0, kMaxBlurPasses);
  p.poisson_taps = r.getInt(j, path, "poisson_taps", 1, kMaxPoissonTaps);
  p.shadow_map_size = r.getPowerOfTwo(j, path, "shadow_map_size", kMinMapSize, kMaxShadowMapSize);
  p.hair_shadows = r.getBool(j, path, "hair_shadows");
  p.dilation = r.getBool(j, path, "dilation");

  const std::string lod_path = SchemaReader::joinPath(path, "lod");
  const Json& lod = r.require(j, path, "lod", "an object");
  r.requireObject(lod, lod_path);
  r.checkKeys(lod, lod_path,
              {"medium_distance_m", "far_distance_m", "medium_blur_passes", "hysteresis"});
  p.lod.medium_distance_m = r.getNumber(lod, lod_path, "medium_distance_m", 0.0, kMaxDistanceM);
  p.lod.far_distance_m =
      r.getNumber(lod, lod_path, "far_distance_m", p.lod.medium_distance_m, kMaxDistanceM);
  // The cheaper level must be cheaper: at most the preset's own pass count.
  p.lod.medium_blur_passes = r.getInt(lod, lod_path, "medium_blur_passes", 0, p.blur_passes);
  p.lod.hysteresis = r.getNumber(lod, lod_path, "hysteresis", 0.0, kMaxHysteresis);
  return p;
}

GpioLineRef readLine(const SchemaReader& r, const Json& j, const std::string& path) {
  GpioLineRef line;
  if (j.is_string()) {
    line.by_name = true;
    line.name = j.get<std::string>();
    if (line.name.empty()) r.fail(path, "line name is empty");
  } else if (j.is_number_integer()) {
    line.offset = static_cast<unsigned>(r.checkInt(j, path, 0, kMaxLineOffset));
  } else {
    r.fail(path, "expected a line offset (integer in " + SchemaReader::range(0, kMaxLineOffset) +
                     ") or a line name (string), got " + SchemaReader::typeOf(j) + " " +
                     SchemaReader::shown(j));
  }
  return line;
}

QualitySwitchWiring readSwitch(const SchemaReader& r, const Json& j, const std::string& path,
                               const BoardConfig& board) {
  r.requireObject(j, path);
  r.checkKeys(j, path,
              {"enabled", "chip", "lines", "active_low", "bias", "debounce_ms", "positions"});
  QualitySwitchWiring w;
  w.enabled = r.getBoolOr(j, path, "enabled", true);
  w.chip = r.getStringOr(j, path, "chip", "");

  const std::string lines_path = SchemaReader::joinPath(path, "lines");
  const Json& lines = r.require(j, path, "lines", "an array of 1 or 2 line offsets or names");
  if (!lines.is_array() || lines.empty() || lines.size() > kMaxSwitchLines) {
    r.fail(lines_path, "expected an array of 1 or 2 line offsets or names, got " +
                           (lines.is_array() ? std::to_string(lines.size()) + " entries"
                                             : SchemaReader::typeOf(lines)));
  }
  for (size_t i = 0; i < lines.size(); ++i) {
    w.lines.push_back(readLine(r, lines[i], lines_path + "[" + std::to_string(i) + "]"));
    if (!w.lines.back().by_name && w.chip.empty()) {
      r.fail(SchemaReader::joinPath(path, "chip"),
             "missing required key (a chip name, path or label: line " + w.lines.back().describe() +
                 " is given by offset)");
    }
  }
  w.active_low = r.getBoolOr(j, path, "active_low", false);
  static const std::string kAsIs = "as-is";
  w.bias = static_cast<GpioBias>(
      r.getChoice(j, path, "bias", {"as-is", "disabled", "pull-up", "pull-down"}, &kAsIs));
  w.debounce_ms = r.getIntOr(j, path, "debounce_ms", 0, kMaxDebounceMs, 20);

  const std::string pos_path = SchemaReader::joinPath(path, "positions");
  w.positions = r.getStringList(j, path, "positions", true);
  const size_t needed = size_t{1} << w.lines.size();
  if (w.positions.size() != needed) {
    r.fail(pos_path, std::to_string(w.positions.size()) + " entries for " +
                         std::to_string(w.lines.size()) + " line(s); need exactly " +
                         std::to_string(needed) + ", one preset per switch position");
  }
  for (size_t i = 0; i < w.positions.size(); ++i) {
    const auto& names = board.presetNames();
    if (std::find(names.begin(), names.end(), w.positions[i]) == names.end()) {
      r.fail(pos_path + "[" + std::to_string(i) + "]",
             SchemaReader::shown(Json(w.positions[i])) +
                 " names no preset (presets: " + SchemaReader::join(names) + ")");
    }
  }
  return w;
}

// A path key that is present must name something: "" would silently mean the built-in head.
std::string getPathOr(const SchemaReader& r, const Json& j, const std::string& path,
                      const std::string& key) {
  const std::string value = r.getStringOr(j, path, key, "");
  if (j.contains(key) && value.empty()) r.fail(SchemaReader::joinPath(path, key), "path is empty");
  return value;
}

BoardScene readScene(const SchemaReader& r, const Json& root) {
  BoardScene scene;
  scene.path = getPathOr(r, root, "", "scene");
  scene.sidecar = getPathOr(r, root, "", "sidecar");
  if (!scene.sidecar.empty() && scene.path.empty()) {
    r.fail("sidecar", "given without scene (a side-car describes the scene's file)");
  }
  // The length first: the entries of an over-long array are not worth checking one by one.
  const auto roots = root.find("asset_roots");
  if (roots != root.end() && roots->is_array() && roots->size() > kMaxBoardAssetRoots) {
    r.fail("asset_roots", std::to_string(roots->size()) + " folders, over the limit of " +
                              std::to_string(kMaxBoardAssetRoots));
  }
  scene.asset_roots = r.getStringList(root, "", "asset_roots", false);
  for (std::size_t i = 0; i < scene.asset_roots.size(); ++i) {
    if (scene.asset_roots[i].empty()) {
      r.fail("asset_roots[" + std::to_string(i) + "]", "path is empty");
    }
  }
  return scene;
}

}  // namespace

const QualityPreset& BoardConfig::preset(const std::string& preset_name) const {
  for (const QualityPreset& p : presets) {
    if (p.name == preset_name) return p;
  }
  throw ConfigError(source + ": board '" + name + "' has no preset '" + preset_name +
                    "' (presets: " + SchemaReader::join(presetNames()) + ")");
}

std::vector<std::string> BoardConfig::presetNames() const {
  std::vector<std::string> names;
  for (const QualityPreset& p : presets) names.push_back(p.name);
  return names;
}

BoardConfig parseBoardConfig(const std::string& json_text, const std::string& source_name) {
  const SchemaReader r(source_name);
  const Json root = parseRejectingDuplicates(json_text, r, kMaxBoardJsonDepth);
  r.requireObject(root, "");
  r.checkKeys(root, "",
              {"name", "description", "egl_platform", "output", "light_map_format",
               "max_light_map_size", "target_fps", "msaa_samples", "presets", "default_preset",
               "quality_switch", "provenance", "scene", "sidecar", "asset_roots"});

  BoardConfig b;
  b.source = source_name;
  b.name = r.getString(root, "", "name");
  static const std::regex kNamePattern("[a-z0-9][a-z0-9_-]{0,63}");
  if (!std::regex_match(b.name, kNamePattern)) {
    r.fail("name", SchemaReader::shown(Json(b.name)) +
                       " is not a board name (lower-case letters, digits, - _)");
  }
  b.description = r.getStringOr(root, "", "description", "");
  b.egl_platform = static_cast<EglPlatformPreference>(
      r.getChoice(root, "", "egl_platform", {"auto", "egl", "osmesa"}, nullptr));

  const Json& output = r.require(root, "", "output", "an object with width and height");
  r.requireObject(output, "output");
  r.checkKeys(output, "output", {"width", "height"});
  b.output_width = r.getInt(output, "output", "width", 16, kMaxOutputSize);
  b.output_height = r.getInt(output, "output", "height", 16, kMaxOutputSize);

  b.light_map_format = static_cast<LightMapFormatPreference>(
      r.getChoice(root, "", "light_map_format", {"auto", "rgba16f", "rgba8"}, nullptr));
  b.max_light_map_size =
      r.getPowerOfTwo(root, "", "max_light_map_size", kMinMapSize, kMaxMaxLightMapSize);
  b.target_fps = r.getInt(root, "", "target_fps", 1, kMaxTargetFps);
  // Optional: a board file from before MSAA keeps rendering single-sampled.
  b.msaa_samples = r.getIntOr(root, "", "msaa_samples", 1, kMaxMsaaSamples, 1);
  if (!isValidMsaaSamples(b.msaa_samples)) {
    r.fail("msaa_samples", std::to_string(b.msaa_samples) +
                               " is not a sample count (allowed: 1, 2, 4, 8, 16; 1 is off)");
  }

  const Json& presets = r.require(root, "", "presets", "an object of named presets");
  r.requireObject(presets, "presets");
  static const std::regex kPresetPattern("[a-z0-9][a-z0-9_-]{0,31}");
  for (const auto& item : presets.items()) {
    const std::string path = "presets." + item.key();
    if (!std::regex_match(item.key(), kPresetPattern)) {
      r.fail(path, "is not a preset name (lower-case letters, digits, - _; at most 32)");
    }
    b.presets.push_back(readPreset(r, item.value(), path, item.key(), b.max_light_map_size));
  }
  for (const char* required : {"low", "medium", "high"}) {
    if (presets.find(required) == presets.end()) {
      r.fail(std::string("presets.") + required,
             "missing required preset (every board has low, medium and high)");
    }
  }

  b.default_preset = r.getString(root, "", "default_preset");
  const auto names = b.presetNames();
  if (std::find(names.begin(), names.end(), b.default_preset) == names.end()) {
    r.fail("default_preset", SchemaReader::shown(Json(b.default_preset)) +
                                 " names no preset (presets: " + SchemaReader::join(names) + ")");
  }

  auto sw = root.find("quality_switch");
  if (sw != root.end()) b.quality_switch = readSwitch(r, *sw, "quality_switch", b);

  const Json& prov = r.require(root, "", "provenance",
                               "an object: which values were verified on hardware, which are "
                               "from datasheets");
  r.requireObject(prov, "provenance");
  r.checkKeys(prov, "provenance", {"verified", "datasheet", "estimated", "sources", "notes"});
  b.provenance.verified = r.getStringList(prov, "provenance", "verified", true);
  b.provenance.datasheet = r.getStringList(prov, "provenance", "datasheet", true);
  b.provenance.estimated = r.getStringList(prov, "provenance", "estimated", false);
  b.provenance.sources = r.getStringList(prov, "provenance", "sources", false);
  b.provenance.notes = r.getStringOr(prov, "provenance", "notes", "");
  b.scene = readScene(r, root);
  const std::pair<const char*, const std::vector<std::string>*> lists[] = {
      {"verified", &b.provenance.verified},
      {"datasheet", &b.provenance.datasheet},
      {"estimated", &b.provenance.estimated}};
  for (const auto& [list, list_entries] : lists) {
    const std::vector<std::string>& entries = *list_entries;
    for (size_t i = 0; i < entries.size(); ++i) {
      if (!pathExists(root, splitPath(entries[i]), 0)) {
        r.fail(std::string("provenance.") + list + "[" + std::to_string(i) + "]",
               SchemaReader::shown(Json(entries[i])) + " names no key in this file");
      }
    }
  }
  return b;
}

namespace {

// What a file is, for the refusal: "a FIFO", "a character device", ...
const char* fileKindName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symlink";
  return "not a regular file";
}

// Closes the descriptor on every path out of readBoardFile().
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

// The whole file, refusing whatever could block, never end or not fit (a FIFO with no writer,
// /dev/zero, a file that keeps growing): one ConfigError line naming the path and the kind.
std::string readBoardFile(const std::string& path) {
  const std::string prefix = path + ": cannot read board config: ";
  const std::string limit = std::to_string(kMaxBoardFileBytes / 1024 / 1024) + " MiB";
  char resolved_buffer[PATH_MAX];
  if (::realpath(path.c_str(), resolved_buffer) == nullptr) {
    throw ConfigError(path + ": cannot open board config: " + std::strerror(errno));
  }
  const std::string resolved = resolved_buffer;
  // Where a symlink pointed, so "a character device" is not read as the link itself.
  struct stat link {};
  const bool is_link = ::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode);
  const std::string via = is_link ? "resolves to " + resolved + ", " : "";
  auto refuseKind = [&](mode_t mode) {
    throw ConfigError(prefix + via + fileKindName(mode) + ", not a regular file");
  };
  // stat() first, because open() of a socket fails with ENXIO, which names no kind.
  struct stat info {};
  if (::stat(resolved.c_str(), &info) != 0) {
    throw ConfigError(path + ": cannot open board config: " + std::strerror(errno));
  }
  if (!S_ISREG(info.st_mode)) refuseKind(info.st_mode);
  // O_NONBLOCK: should a FIFO take the file's place after the stat(), open() and read() return
  // at once instead of waiting for a writer; O_NOFOLLOW: nor may a symlink take it.
  FileDescriptor file;
  file.fd = ::open(resolved.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOFOLLOW);
  if (file.fd < 0) throw ConfigError(path + ": cannot open board config: " + std::strerror(errno));
  if (::fstat(file.fd, &info) != 0) throw ConfigError(prefix + "fstat: " + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) refuseKind(info.st_mode);
  if (static_cast<std::uintmax_t>(info.st_size) > kMaxBoardFileBytes) {
    throw ConfigError(prefix + via + std::to_string(info.st_size) + " bytes, over the " + limit +
                      " limit for a board file");
  }
  // Reads go on past st_size until the text is over the cap, so a file that grows while it is
  // read is seen rather than cut off or read forever; whole chunks, because some kernel files
  // (/proc/self/pagemap) refuse reads that are not a multiple of their record.
  std::string text;
  text.reserve(static_cast<std::size_t>(info.st_size));
  char chunk[64 * 1024];
  while (text.size() <= kMaxBoardFileBytes) {
    const ssize_t n = ::read(file.fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ConfigError(prefix + "read: " + std::strerror(errno));
    if (n == 0) break;
    text.append(chunk, static_cast<std::size_t>(n));
  }
  if (text.size() > kMaxBoardFileBytes) {
    throw ConfigError(prefix + via + "grew past the " + limit +
                      " limit for a board file while being read");
  }
  return text;
}

}  // namespace

namespace {

// Relative to the board file's folder, so a board works from whatever folder the kiosk is
// started in (the systemd unit's is /).
std::string besideBoard(const std::string& board_path, const std::string& path) {
  if (path.empty()) return path;
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  std::error_code ignored;
  const std::filesystem::path folder =
      std::filesystem::absolute(std::filesystem::path(board_path), ignored).parent_path();
  return (folder / p).lexically_normal().string();
}

}  // namespace

BoardConfig loadBoardConfig(const std::string& path) {
  BoardConfig board = parseBoardConfig(readBoardFile(path), path);
  // "builtin:" names a scene made in code, not a file.
  if (board.scene.path.rfind("builtin:", 0) != 0) {
    board.scene.path = besideBoard(path, board.scene.path);
  }
  board.scene.sidecar = besideBoard(path, board.scene.sidecar);
  for (std::string& root : board.scene.asset_roots) root = besideBoard(path, root);
  return board;
}

void applyBoard(const BoardConfig& board, RenderSettings* settings) {
  settings->width = board.output_width;
  settings->height = board.output_height;
  settings->light_map_format = board.light_map_format;
  settings->msaa_samples = board.msaa_samples;
}

void applyPreset(const QualityPreset& preset, RenderSettings* settings) {
  settings->light_map_size = preset.light_map_size;
  settings->blur_passes = preset.blur_passes;
  settings->poisson_taps = preset.poisson_taps;
  settings->shadow_map_size = preset.shadow_map_size;
  settings->hair_shadows = preset.hair_shadows;
  settings->dilation = preset.dilation;
  settings->lod_medium_distance_m = preset.lod.medium_distance_m;
  settings->lod_far_distance_m = preset.lod.far_distance_m;
  settings->lod_medium_blur_passes = preset.lod.medium_blur_passes;
  settings->lod_hysteresis = preset.lod.hysteresis;
}

namespace {

std::string onRenderer(const GpuLimits& limits) {
  return limits.renderer.empty() ? "" : " on \"" + limits.renderer + "\"";
}

// A square map larger than GL_MAX_TEXTURE_SIZE cannot be allocated at all.
void fitMapSize(const char* what, const std::string& owner, int* size, const GpuLimits& limits,
                std::vector<std::string>* warnings) {
  if (limits.max_texture_size <= 0 || *size <= limits.max_texture_size) return;
  const int lowered = floorPowerOfTwo(limits.max_texture_size);
  warnings->push_back(owner + ": " + what + " lowered from " + std::to_string(*size) + " to " +
                      std::to_string(lowered) + ": GL_MAX_TEXTURE_SIZE is " +
                      std::to_string(limits.max_texture_size) + onRenderer(limits));
  *size = lowered;
}

}  // namespace

std::string sampleCountsText(const GpuLimits& limits) {
  std::string counts;
  for (int c : limits.color_sample_counts)
    counts += (counts.empty() ? "" : ", ") + std::to_string(c);
  return "RGBA8 renderbuffers take " +
         (counts.empty() ? std::string("no multisampling") : counts + " samples") +
         " (GL_MAX_SAMPLES " + std::to_string(limits.max_samples) + ")";
}

std::vector<std::string> fitPresetToLimits(QualityPreset* preset, const GpuLimits& limits) {
  std::vector<std::string> warnings;
  const std::string owner = "preset '" + preset->name + "'";
  fitMapSize("light_map_size", owner, &preset->light_map_size, limits, &warnings);
  fitMapSize("shadow_map_size", owner, &preset->shadow_map_size, limits, &warnings);
  return warnings;
}

std::vector<std::string> fitBoardToLimits(BoardConfig* board, const GpuLimits& limits) {
  std::vector<std::string> warnings;
  const std::string owner = "board '" + board->name + "'";
  if (board->light_map_format == LightMapFormatPreference::kRgba16f &&
      !limits.float_render_targets) {
    // Irradiance above 1 clips in RGBA8; the file asked for the float format explicitly.
    warnings.push_back(owner +
                       ": light_map_format lowered from rgba16f to rgba8: RGBA16F is not "
                       "colour-renderable" +
                       onRenderer(limits) +
                       " (no EXT_color_buffer_half_float or EXT_color_buffer_float)");
    board->light_map_format = LightMapFormatPreference::kRgba8;
  }
  if (limits.max_samples > 0) {
    const int fitted = fitMsaaSamples(board->msaa_samples, limits.color_sample_counts);
    if (fitted != board->msaa_samples) {
      warnings.push_back(owner + ": msaa_samples lowered from " +
                         std::to_string(board->msaa_samples) + " to " + std::to_string(fitted) +
                         ": " + sampleCountsText(limits) + onRenderer(limits));
      board->msaa_samples = fitted;
    }
  }
  fitMapSize("max_light_map_size", owner, &board->max_light_map_size, limits, &warnings);
  for (QualityPreset& p : board->presets) {
    for (std::string& w : fitPresetToLimits(&p, limits)) warnings.push_back(std::move(w));
  }
  return warnings;
}

}  // namespace skin
