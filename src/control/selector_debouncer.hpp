// The quality switch's pure logic: edge events in, a settled switch position out. No libgpiod;
// the platform's line source and the tests feed it the same way.
#pragma once

#include <cstdint>
#include <optional>

#include "platform/gpio/line_source.hpp"

namespace skin {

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

}  // namespace skin
