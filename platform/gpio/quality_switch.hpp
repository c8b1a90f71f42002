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
#include "selector_debouncer.hpp"

namespace skin {

// Where the lines come from: libgpiod 1.6 (gpiod_v1_backend.cpp), a build without libgpiod, or a
// test's scripted source. Every call is non-blocking.
class GpioLineSource {
 public:
  virtual ~GpioLineSource() = default;
  // Requests the lines as inputs with both-edge events; false with a one-line reason.
  virtual bool open(const QualitySwitchWiring& wiring, std::string* error) = 0;
  // Logical levels now (active-low applied), bit i = lines[i].
  virtual bool readLevels(unsigned* levels, std::string* error) = 0;
  // Appends the edges queued since the last call, never waiting for one. false when the lines
  // are lost (chip removed, read error), with the reason.
  virtual bool readEvents(std::vector<EdgeEvent>* events, std::string* error) = 0;
  // What open() resolved, e.g. `gpiochip0 [pinctrl-bcm2711] line 17 "GPIO17"`, one per line.
  virtual std::vector<std::string> describeLines() const = 0;
};

// libgpiod 1.6 when the build found it, otherwise a source whose open() says it was built
// without libgpiod.
std::unique_ptr<GpioLineSource> makeSystemLineSource();

int64_t monotonicNowNs();
int64_t realtimeNowNs();

// errno by name ("EBUSY"), for one-line messages.
const char* errnoName(int err);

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

// For `skinrender gpio-check --board FILE`: opens the board's switch, reads the lines and says,
// over a few lines, what they read and which preset that selects. Never throws.
std::string describeSwitchNow(const BoardConfig& board);
std::string describeSwitchNow(const BoardConfig& board, std::unique_ptr<GpioLineSource> source);

}  // namespace skin
