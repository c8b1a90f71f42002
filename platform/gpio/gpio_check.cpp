// `skinrender gpio-check`: the switch as this build reads it (libgpiod, or the build without).
#include "quality_switch.hpp"

namespace skin {

std::string describeSwitchNow(const BoardConfig& board) {
  return describeSwitchNow(board, makeSystemLineSource());
}

}  // namespace skin
