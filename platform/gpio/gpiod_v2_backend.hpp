// The libgpiod 2.x line source (Debian 13's libgpiod3, Ubuntu 24.04, current Raspberry Pi OS).
// Every libgpiod 2.x call of skin-es is in gpiod_v2_backend.cpp; the tests link that file against
// a fake of those calls (tests/fakes/fake_gpiod_v2.cpp).
#pragma once

#include <memory>
#include <string>

#include "platform/gpio/line_source.hpp"

namespace skin {

// `device_dir` is where the chips' device nodes are (gpiochip0, ...): 2.x opens chips by path
// only, so a chip given by number or label, and a line given only by name, are found by listing
// it. Tests point it at the fake's folder.
std::unique_ptr<GpioLineSource> makeGpiodV2LineSource(const std::string& device_dir = "/dev");

}  // namespace skin
