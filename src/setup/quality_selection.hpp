// Which preset runs, and when it changes: --quality wins; else the board's quality switch, read
// from its GPIO lines or from a --gpio-script; else the board's default preset. The line source
// is chosen here and nowhere else.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/board_config.hpp"
#include "control/quality_switch.hpp"
#include "control/scripted_line_source.hpp"
#include "platform/gpio/line_source.hpp"

namespace skin {

struct QualityRequest {
  std::string preset;       // --quality: a preset of the board; empty: the switch decides
  std::string gpio_script;  // --gpio-script: timed edges instead of the board's GPIO lines
};

// Where `board`'s switch is read from: null when it is not read (--quality given, or no switch
// wired), the script when one is given (it runs on `script_clock`), else the system's GPIO
// lines. Opens nothing, so a caller can refuse a bad request before it touches the switch in
// use. Throws BadOption for a script on a board without a switch and for a malformed script.
std::unique_ptr<GpioLineSource> qualitySwitchSourceFor(const BoardConfig& board,
                                                       const QualityRequest& request,
                                                       const SimulatedClock* script_clock);

class QualitySelection {
 public:
  // Opens the switch on `source` (null: not read); the position at start-up selects preset().
  // `script_clock` is the scripted source's clock (the frame clock); the system's lines run on
  // the monotonic clock.
  QualitySelection(const BoardConfig& board, const QualityRequest& request,
                   std::unique_ptr<GpioLineSource> source, const SimulatedClock* script_clock);

  const std::string& preset() const { return preset_; }
  // Once per frame, between frames: the preset to switch to when the settled position selects
  // another one. Never throws; faults become warnings.
  std::optional<std::string> pollPresetChange();
  // Warning lines not yet taken (switch faults), one line each.
  std::vector<std::string> takeWarnings();
  // --quality was given while a switch is wired or scripted: the switch is not read.
  bool qualityOverridesSwitch() const { return quality_overrides_switch_; }
  // The switch's outages and re-opens since it was opened; null when no switch is read.
  const SwitchFaultCounts* switchFaults() const {
    return switch_ ? &switch_->faultCounts() : nullptr;
  }

 private:
  std::int64_t nowNs() const;

  std::unique_ptr<QualitySwitch> switch_;
  const SimulatedClock* script_clock_ = nullptr;  // null: the system's lines, monotonic clock
  std::string preset_;
  bool quality_overrides_switch_ = false;
};

// qualitySwitchSourceFor() and the selection on it, in one step.
QualitySelection openQualitySelection(const BoardConfig& board, const QualityRequest& request,
                                      const SimulatedClock* script_clock);

}  // namespace skin
