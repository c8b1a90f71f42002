// The GPIO quality switch: a board's selector lines (QualitySwitchWiring) read through a
// GpioLineSource, debounced, and turned into preset changes that the frame loop picks up at a
// frame boundary. Nothing here throws into the render loop: faults become one warning line and
// the preset in use stays. Lines that are lost (the chip removed, a read error, a request or a
// level read that fails) are re-opened with back-off while rendering goes on.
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

// When to try the lines again during an outage: first 0.5 s after the loss, then after twice
// the previous wait, at most 8 s, so a chip that comes back is found within 8 s and a chip that
// stays away costs one open() every 8 s.
class ReopenBackoff {
 public:
  static constexpr int64_t kFirstDelayNs = 500 * int64_t{1000000};
  static constexpr int64_t kMaxDelayNs = 8000 * int64_t{1000000};

  // The lines were lost at `now_ns`: the first try is kFirstDelayNs later.
  void start(int64_t now_ns);
  bool due(int64_t now_ns) const { return now_ns >= next_try_ns_; }
  // A try at `now_ns` failed: the next one waits twice as long (at most kMaxDelayNs).
  void failed(int64_t now_ns);
  int64_t nextTryNs() const { return next_try_ns_; }
  int64_t delayNs() const { return delay_ns_; }

 private:
  int64_t delay_ns_ = kFirstDelayNs;
  int64_t next_try_ns_ = 0;
};

// What the switch went through, for the kiosk's stats: an outage begins when the lines are lost
// (or cannot be had at start-up) and ends at a successful re-open.
struct SwitchFaultCounts {
  int outages = 0;          // lines lost or unavailable, once per outage
  int reopen_attempts = 0;  // open() + first level read tried during outages, failed or not
  int reopens = 0;          // outages ended by a successful re-open
  bool lost_now = false;    // in an outage at this moment
};

class QualitySwitch {
 public:
  // Opens and reads the switch; the position at start-up selects currentPreset(). A board with
  // no (or a disabled) switch, or any fault, leaves the board's default preset; after a fault
  // the lines are tried again with back-off, as after a loss while running.
  QualitySwitch(const BoardConfig& board, std::unique_ptr<GpioLineSource> source, int64_t now_ns);

  // Called by the frame loop once per frame, between frames. Returns the preset to switch to
  // when the settled position selects another preset than the current one; cheap and
  // non-blocking (one poll() with zero timeout per line). During an outage it re-opens the
  // lines when the back-off is due; the position read then may select another preset.
  std::optional<std::string> pollPresetChange(int64_t now_ns);

  const std::string& currentPreset() const { return current_preset_; }
  // False when the board has no switch or the lines are lost (see takeWarnings()).
  bool active() const { return active_; }
  const SwitchFaultCounts& faultCounts() const { return counts_; }
  // Warning lines not yet taken: one when an outage begins (at start-up or while running) and
  // one when a re-open ends it; nothing for the failed tries in between.
  std::vector<std::string> takeWarnings();
  // One line: the wiring, the lines read and the preset they select (or why not).
  std::string describe() const;

 private:
  void beginOutage(const std::string& what, const char* consequence, int64_t now_ns);
  // Opens the lines and reads their levels; on failure closes them again.
  bool openAndRead(unsigned* levels, std::string* error);
  std::optional<std::string> tryReopen(int64_t now_ns);

  QualitySwitchWiring wiring_;
  std::string default_preset_;
  std::unique_ptr<GpioLineSource> source_;
  SelectorDebouncer debouncer_;
  std::string current_preset_;
  bool active_ = false;
  ReopenBackoff backoff_;
  SwitchFaultCounts counts_;
  int attempts_this_outage_ = 0;
  std::string last_error_;  // of the loss, then of the latest failed try
  std::vector<std::string> warnings_;
  std::vector<EdgeEvent> scratch_;
};

// For `skinrender gpio-check --board FILE`: opens the board's switch through `source`, reads the
// lines and says, over a few lines, what they read and which preset that selects. Never throws.
std::string describeSwitchNow(const BoardConfig& board, std::unique_ptr<GpioLineSource> source);

}  // namespace skin
