#include "app/cli_common.hpp"

#include <filesystem>
#include <iostream>
#include <map>

#include "config/board_config.hpp"
#include "gl/gl.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/input_error.hpp"

namespace skin {

void addBoardOption(CLI::App& command, std::string* board) {
  command
      .add_option("--board", *board,
                  "Board config: a shipped board name (see `skinrender boards`) or a JSON file")
      ->default_str("generic-mesa");
}

void addPlatformOption(CLI::App& command, std::optional<PlatformChoice>* platform) {
  static const std::map<std::string, PlatformChoice> kPlatforms = {
      {"auto", PlatformChoice::kAuto},
      {"egl", PlatformChoice::kEgl},
      {"osmesa", PlatformChoice::kOsMesa}};
  command
      .add_option("--platform", *platform,
                  "Headless platform: auto (EGL, then OSMesa), egl, osmesa")
      ->transform(CLI::CheckedTransformer(kPlatforms, CLI::ignore_case))
      ->default_str("the board's egl_platform (generic-mesa: auto)");
}

void addSceneOptions(CLI::App& command, std::string* scene_path, std::string* sidecar) {
  command.add_option("--scene", *scene_path,
                     "glTF 2.0 file (.gltf/.glb), or a built-in scene: builtin:head (the "
                     "default) or builtin:slab (a flat slab of skin with a straight shadow edge, "
                     "whose scattered answer is known in closed form)");
  command.add_option("--sidecar", *sidecar,
                     "Side-car JSON for --scene: mesh roles and external maps (default: "
                     "<scene>.skin.json next to the file)");
  // Both go to the loader's process-wide defaults (setLoadDefaults), which every LoadOptions
  // starts from, so each command that loads a scene honours them.
  command
      .add_option_function<std::size_t>(
          "--memory-budget",
          [](const std::size_t& megabytes) {
            LoadDefaults defaults = loadDefaults();
            defaults.memory_budget_bytes = megabytes << 20;
            setLoadDefaults(defaults);
          },
          "Memory a --scene file may cost, in MiB, checked before anything is allocated; over "
          "it the file is refused (exit 2)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20))
      ->default_str(std::to_string(defaultMemoryBudgetBytes() >> 20) +
                    (memTotalQuarterBytes() ? " (a quarter of MemTotal)" : " (MemTotal unknown)"));
  command.add_option_function<std::vector<std::string>>(
      "--asset-root",
      [](const std::vector<std::string>& folders) {
        LoadDefaults defaults = loadDefaults();
        for (const std::string& f : folders) {
          if (!std::filesystem::is_directory(f)) {
            throw CLI::ValidationError("--asset-root", "'" + f + "' is not a folder");
          }
          defaults.asset_roots.push_back(f);
        }
        setLoadDefaults(defaults);
      },
      "A folder besides the model's (and the side-car's) that its URIs and the side-car's "
      "paths may read (repeatable)");
  // A loader default too, like the two above.
  command.add_flag_callback(
      "--strict",
      [] {
        LoadDefaults defaults = loadDefaults();
        defaults.strict = true;
        setLoadDefaults(defaults);
      },
      "Refuse a --scene skin mesh without UVs (exit 2) instead of drawing it pre-integrated "
      "with a warning");
}

void addSizeOption(CLI::App& command, std::optional<ImageSize>* size,
                   const std::string& default_text) {
  const CLI::Validator size_format(
      [](std::string& text) {
        ImageSize parsed;
        return parseImageSize(text, &parsed)
                   ? std::string()
                   : "'" + text + "' is not WIDTHxHEIGHT with each side in 1..16384 (e.g. 800x480)";
      },
      "WxH");
  command
      .add_option_function<std::string>(
          "--size",
          [size](const std::string& text) {
            ImageSize parsed;
            if (parseImageSize(text, &parsed)) *size = parsed;
          },
          "Image size WIDTHxHEIGHT")
      ->check(size_format)
      ->default_str(default_text);
}

void addMsaaOption(CLI::App& command, std::optional<int>* samples) {
  command
      .add_option("--msaa", *samples,
                  "Samples per pixel of the final pass: 1 (off), 2, 4, 8 or 16; lowered to what "
                  "the GPU's RGBA8 renderbuffers take (GL_MAX_SAMPLES), with a warning")
      ->check(CLI::IsMember({1, 2, 4, 8, 16}))
      ->default_str("the board's msaa_samples (generic-mesa: 4)");
}

HeadlessContext openHeadlessContext(PlatformChoice platform, bool verbose) {
  std::vector<std::string> attempts;
  HeadlessContext gl;
  try {
    gl.context = createHeadlessContext(platform, &attempts);
  } catch (const PlatformError&) {
    for (const auto& line : attempts) std::cerr << "skinrender: tried " << line << "\n";
    throw;
  }
  if (verbose) {
    for (const auto& line : attempts) std::cerr << "skinrender: tried " << line << "\n";
  }
  gl.caps = detectCapabilities(*gl.context);
  std::cerr << "skinrender: platform " << gl.context->platformName() << " (" << gl.context->detail()
            << "), GL_RENDERER " << gl.caps.renderer << ", " << gl.caps.version << "\n";
  return gl;
}

void printWarnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::cerr << "skinrender: warning: " << w << "\n";
}

int reportFailures(const std::function<int()>& command) {
  try {
    return command();
  } catch (const std::invalid_argument& e) {
    std::cerr << "skinrender: " << e.what() << "\n";
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "skinrender: " << e.what() << "\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "skinrender: " << e.what() << "\n";
    return 2;
  } catch (const GlError& e) {
    std::cerr << "skinrender: GL error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "skinrender: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace skin
