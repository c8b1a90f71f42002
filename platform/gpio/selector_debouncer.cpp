#include "selector_debouncer.hpp"

#include <cstdlib>

namespace skin {

SelectorDebouncer::SelectorDebouncer(unsigned num_lines, int64_t debounce_ns)
    : num_lines_(num_lines), debounce_ns_(debounce_ns < 0 ? 0 : debounce_ns) {}

void SelectorDebouncer::reset(unsigned levels, int64_t now_ns) {
  levels_ = levels & ((1u << num_lines_) - 1);
  last_edge_ns_ = now_ns;
  settled_at_reset_ = true;
}

void SelectorDebouncer::onEdge(const EdgeEvent& event) {
  if (event.bit >= num_lines_) return;
  const unsigned mask = 1u << event.bit;
  levels_ = event.rising ? (levels_ | mask) : (levels_ & ~mask);
  // Events of different lines may arrive out of order; the latest edge decides the quiet time.
  if (settled_at_reset_ || event.timestamp_ns > last_edge_ns_) last_edge_ns_ = event.timestamp_ns;
  settled_at_reset_ = false;
}

std::optional<unsigned> SelectorDebouncer::settledPosition(int64_t now_ns) const {
  if (settled_at_reset_ || now_ns - last_edge_ns_ >= debounce_ns_) return levels_;
  return std::nullopt;
}

int64_t eventTimeToMonotonicNs(int64_t event_ns, int64_t monotonic_now_ns,
                               int64_t realtime_now_ns) {
  // The two clocks differ by decades on any running system, so whichever the stamp is nearer to
  // is the one it was taken on.
  if (std::llabs(event_ns - realtime_now_ns) < std::llabs(event_ns - monotonic_now_ns)) {
    return event_ns - (realtime_now_ns - monotonic_now_ns);
  }
  return event_ns;
}

}  // namespace skin
