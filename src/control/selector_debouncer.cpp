#include "control/selector_debouncer.hpp"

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

}  // namespace skin
