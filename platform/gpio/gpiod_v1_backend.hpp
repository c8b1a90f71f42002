// The libgpiod 1.6 line source. Every libgpiod 1.6 call of skin-es is in gpiod_v1_backend.cpp; the
// tests link that file against a fake of those calls (tests/fakes/fake_gpiod.cpp).
#pragma once

#include <memory>

#include "platform/gpio/line_source.hpp"

namespace skin {

std::unique_ptr<GpioLineSource> makeGpiodV1LineSource();

}  // namespace skin
