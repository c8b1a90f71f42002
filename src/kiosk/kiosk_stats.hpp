// Frame-time statistics a kiosk can keep forever in constant memory, and the process numbers
// a soak watches (resident memory).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/atomic_file.hpp"  // writeFileAtomically, for the stats file

namespace skin {

// Frame times in 0.1 ms bins up to 2 s (one overflow bin past that): percentiles without keeping
// the samples, so a run of months does not grow.
class FrameTimeHistogram {
 public:
  FrameTimeHistogram();
  void add(double ms);
  void clear();
  std::int64_t count() const { return count_; }
  // The upper edge of the bin holding the q-quantile (q in [0, 1]); 0 with no samples.
  double percentileMs(double q) const;
  double meanMs() const { return count_ ? sum_ms_ / static_cast<double>(count_) : 0.0; }

 private:
  static constexpr double kBinMs = 0.1;
  std::vector<std::uint32_t> bins_;
  std::int64_t count_ = 0;
  double sum_ms_ = 0.0;
};

// Resident set size from /proc/self/statm, in bytes (0 where unreadable).
std::size_t residentBytes();

}  // namespace skin
