// What every skinrender subcommand shares: the options several of them take (declared here once,
// with one help text each), the WxH format, opening the headless context, and how failures
// reach the user (one line on stderr; exit 2 for bad input, 1 for GL and platform failures).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gl/capabilities.hpp"
#include "platform/gl_context.hpp"
#include "setup/bad_option.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {

// --board NAME|FILE (default generic-mesa).
void addBoardOption(CLI::App& command, std::string* board);
// --platform auto|egl|osmesa; left unset, the board's egl_platform decides.
void addPlatformOption(CLI::App& command, std::optional<PlatformChoice>* platform);
// --scene FILE and --sidecar FILE: a glTF head instead of the built-in one; --memory-budget MB
// and --asset-root DIR (repeatable): the loader's limits for it (see gltf_loader.hpp).
void addSceneOptions(CLI::App& command, std::string* scene_path, std::string* sidecar);
// --size WxH (parseImageSize); `default_text` says what an unset size means for this command.
void addSizeOption(CLI::App& command, std::optional<ImageSize>* size,
                   const std::string& default_text);
// --msaa N: samples per pixel of the final pass (1, 2, 4, 8, 16); unset, the board's
// msaa_samples. Lowered to what the context takes, with a warning.
void addMsaaOption(CLI::App& command, std::optional<int>* samples);

struct HeadlessContext {
  std::unique_ptr<GlContext> context;
  GlCapabilities caps;
};
// Creates the context and says which platform and GL_RENDERER it got. Every fallback step tried
// is printed when creation fails (then PlatformError is rethrown) and, with `verbose`, always.
HeadlessContext openHeadlessContext(PlatformChoice platform, bool verbose);

// "skinrender: warning: <line>" for each.
void printWarnings(const std::vector<std::string>& warnings);

// Runs `command` and turns every exception into one line and an exit code: 2 for bad input
// (BadOption and other std::invalid_argument, board ConfigError, glTF InputError), 1 for GL,
// platform and other runtime failures. Nothing escapes to std::terminate.
int reportFailures(const std::function<int()>& command);

}  // namespace skin
