// The quality switch's pure logic: edge events in, a settled switch position out. No libgpiod;
// the backend (gpiod_v1_backend.cpp) and the tests feed it the same way.
#pragma once

#include <cstdint>
#include <optional>

namespace skin {

// One edge on one selector line. Levels are logical (active-low already applied by the backend),
// timestamps are CLOCK_MONOTONIC nanoseconds.
struct EdgeEvent {
  unsigned bit = 0;  // which selector line: 0 = lines[0] (bit 0), 1 = lines[1] (bit 1)
  bool rising = false;
  int64_t timestamp_ns = 0;
};

// Debounces a 1- or 2-line selector. A mechanical contact bounces for a few milliseconds, and a
// rotary switch moves its two bits at slightly different times, so a position counts only once
// *every* line has been quiet for the debounce time: bounces and the in-between codes of a
// 2-bit move are never reported.
class SelectorDebouncer {
 public:
  SelectorDebouncer(unsigned num_lines, int64_t debounce_ns);

  // The levels read at start-up (bit i = line i). They count as settled at once: the switch
  // position at start-up selects the initial preset.
  void reset(unsigned levels, int64_t now_ns);
  // The level after the edge is what counts (rising = 1), so a lost or doubled event cannot
  // leave the level inverted.
  void onEdge(const EdgeEvent& event);
  // The settled position at `now_ns`, or nullopt while some line changed less than the debounce
  // time ago.
  std::optional<unsigned> settledPosition(int64_t now_ns) const;

  unsigned levels() const { return levels_; }  // as of the last event, settled or not
  unsigned numLines() const { return num_lines_; }
  int64_t debounceNs() const { return debounce_ns_; }

 private:
  unsigned num_lines_;
  int64_t debounce_ns_;
  unsigned levels_ = 0;
  int64_t last_edge_ns_ = 0;
  bool settled_at_reset_ = true;
};

// Kernels before 5.7 stamp v1 line events with CLOCK_REALTIME, later ones with CLOCK_MONOTONIC.
// Given both clocks now, returns the event time on the monotonic clock.
int64_t eventTimeToMonotonicNs(int64_t event_ns, int64_t monotonic_now_ns, int64_t realtime_now_ns);

}  // namespace skin
