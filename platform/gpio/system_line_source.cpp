// The line source skinrender uses when libgpiod was found: the backend of the API the build
// chose (SKIN_GPIOD_API, set by platform/gpio/CMakeLists.txt from the version found).
#include <gpiod.h>

#include <string>

#if SKIN_GPIOD_API == 2
#include "platform/gpio/gpiod_v2_backend.hpp"
#elif SKIN_GPIOD_API == 1
#include "platform/gpio/gpiod_v1_backend.hpp"
#else
#error "SKIN_GPIOD_API must be 1 or 2 when libgpiod is found"
#endif

namespace skin {

std::unique_ptr<GpioLineSource> makeSystemLineSource() {
#if SKIN_GPIOD_API == 2
  return makeGpiodV2LineSource();
#else
  return makeGpiodV1LineSource();
#endif
}

const char* gpioBackendName() {
  // The shared library's own version, not the headers': the two differ after an upgrade.
#if SKIN_GPIOD_API == 2
  static const std::string name = std::string("libgpiod ") + gpiod_api_version();
#else
  static const std::string name = std::string("libgpiod ") + gpiod_version_string();
#endif
  return name.c_str();
}

}  // namespace skin
