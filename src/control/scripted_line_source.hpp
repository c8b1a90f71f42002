// A quality switch driven by a script instead of GPIO lines, for rehearsing a board's switch
// wiring on a machine without one (`skinrender render --gpio-script FILE`). It feeds the same
// QualitySwitch (debounce, preset selection) that the libgpiod backend feeds.
//
// Script: one event per line, `<time_ms> <line> <0|1>` (line = selector bit), `#` comments;
// an optional first line `initial <levels>` gives the levels at start-up (bit i = line i).
// `<time_ms> gone` removes the chip (the next poll loses the lines and open() fails) until a
// later `<time_ms> back`, so a board's behaviour while its GPIO chip is away can be rehearsed;
// edges scripted while it is gone move the switch without being seen until the re-open.
// Times are on the render's simulated clock: frame n starts at n * 1000 / target_fps ms.
#pragma once

#include <memory>
#include <string>

#include "platform/gpio/line_source.hpp"

namespace skin {

class SimulatedClock {
 public:
  void setMs(double ms) { now_ns_ = static_cast<int64_t>(ms * 1e6); }
  int64_t nowNs() const { return now_ns_; }

 private:
  int64_t now_ns_ = 0;
};

// Throws std::invalid_argument "<file>:<line>: <what is wrong>" for a malformed script.
std::unique_ptr<GpioLineSource> loadScriptedLineSource(const std::string& path,
                                                       const SimulatedClock* clock);

}  // namespace skin
