#include "setup/gpio_check.hpp"

#include "control/quality_switch.hpp"
#include "platform/gpio/line_source.hpp"

namespace skin {

std::string describeSwitchNow(const BoardConfig& board) {
  return describeSwitchNow(board, makeSystemLineSource());
}

}  // namespace skin
