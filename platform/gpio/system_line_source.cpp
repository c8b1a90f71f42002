// The line source skinrender uses when libgpiod 1.x was found.
#include "platform/gpio/gpiod_v1_backend.hpp"

namespace skin {

std::unique_ptr<GpioLineSource> makeSystemLineSource() {
  return makeGpiodV1LineSource();
}

}  // namespace skin
