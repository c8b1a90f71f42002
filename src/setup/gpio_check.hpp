// `skinrender gpio-check`: the board's quality switch as this build reads it (libgpiod, or the
// build without).
#pragma once

#include <string>

#include "config/board_config.hpp"

namespace skin {

// describeSwitchNow() through the system's line source. Never throws.
std::string describeSwitchNow(const BoardConfig& board);

}  // namespace skin
