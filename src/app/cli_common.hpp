// What every skinrender subcommand shares: the WxH option format and how failures reach the
// user (one line on stderr; exit 2 for bad input, 1 for GL and platform failures).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>

#include "config/board_config.hpp"
#include "gl/capabilities.hpp"
#include "platform/gl_context.hpp"
#include "scene/scene.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {

// Bad input found after parsing (an option value the live context rejects, a file that cannot
// be written): one line naming the option, exit code 2.
class BadOption : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// "800x480" (or "800X480"), each side in 1..16384.
bool parseSize(const std::string& text, int* width, int* height);
CLI::Validator sizeValidator();

// --platform auto|egl|osmesa, the same for every subcommand that opens a context.
void addPlatformOption(CLI::App& command, PlatformChoice* platform);

// Runs `command` and turns every exception into one line and an exit code: 2 for bad input
// (BadOption and other std::invalid_argument, board ConfigError, glTF InputError), 1 for GL,
// platform and other runtime failures. Nothing escapes to std::terminate.
int reportFailures(const std::function<int()>& command);

}  // namespace skin
