// The GPIO quality switch: a board's selector lines (QualitySwitchWiring) read through a
// GpioLineSource, debounced, and turned into preset changes that the frame loop picks up at a
// frame boundary. Nothing here throws into the render loop: faults become one warning line and
// the preset in use stays.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/board_config.hpp"
#include "control/selector_debouncer.hpp"
#include "platform/gpio/line_source.hpp"

namespace skin {

// The lines a board's wiring names, as the platform's line source requests them.
GpioLineRequest lineRequestFor(const QualitySwitchWiring& wiring);

class QualitySwitch {
 public:
  // Opens and reads the switch; the position at start-up selects currentPreset(). A board with
  // no (or a disabled) switch, or any fault, leaves the board's default preset.
  QualitySwitch(const BoardConfig& board, std::unique_ptr<GpioLineSource> source, int64_t now_ns);

  // Called by the frame loop once per frame, between frames. Returns the preset to switch to
  // when the settled position selects another preset than the current one; cheap and
  // non-blocking (one poll() with zero timeout per line).
  std::optional<std::string> pollPresetChange(int64_t now_ns);

  const std::string& currentPreset() const { return current_preset_; }
  // False when the board has no switch or the switch failed (see takeWarnings()).
  bool active() const { return active_; }
  // Warning lines not yet taken: faults at start-up and while running, one line each.
  std::vector<std::string> takeWarnings();
  // One line: the wiring, the lines read and the preset they select (or why not).
  std::string describe() const;

 private:
  void fault(const std::string& what, const char* consequence);

  QualitySwitchWiring wiring_;
  std::string default_preset_;
  std::unique_ptr<GpioLineSource> source_;
  SelectorDebouncer debouncer_;
  std::string current_preset_;
  bool active_ = false;
  std::vector<std::string> warnings_;
  std::vector<EdgeEvent> scratch_;
};

// For `skinrender gpio-check --board FILE`: opens the board's switch through `source`, reads the
// lines and says, over a few lines, what they read and which preset that selects. Never throws.
std::string describeSwitchNow(const BoardConfig& board, std::unique_ptr<GpioLineSource> source);

}  // namespace skin
