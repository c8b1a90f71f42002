#include "app/cli_common.hpp"

#include <cstdio>
#include <iostream>

#include "config/board_config.hpp"
#include "gl/gl.hpp"
#include "platform/gl_context.hpp"
#include "scene/input_error.hpp"

namespace skin {

bool parseSize(const std::string& text, int* width, int* height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 1 || h < 1 || w > 16384 || h > 16384) {
    return false;
  }
  *width = w;
  *height = h;
  return true;
}

CLI::Validator sizeValidator() {
  return CLI::Validator(
      [](std::string& text) {
        int w = 0, h = 0;
        return parseSize(text, &w, &h)
                   ? std::string()
                   : "'" + text + "' is not WIDTHxHEIGHT with each side in 1..16384 (e.g. 800x480)";
      },
      "WxH");
}

void addPlatformOption(CLI::App& command, PlatformChoice* platform) {
  static const std::map<std::string, PlatformChoice> kPlatforms = {
      {"auto", PlatformChoice::kAuto},
      {"egl", PlatformChoice::kEgl},
      {"osmesa", PlatformChoice::kOsMesa}};
  command
      .add_option("--platform", *platform,
                  "Headless platform: auto (EGL, then OSMesa), egl, osmesa")
      ->transform(CLI::CheckedTransformer(kPlatforms, CLI::ignore_case))
      ->default_str("auto");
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
