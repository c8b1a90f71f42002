#include "kiosk/kiosk_stats.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace skin {

FrameTimeHistogram::FrameTimeHistogram() : bins_(20001, 0) {}

void FrameTimeHistogram::add(double ms) {
  if (!std::isfinite(ms) || ms < 0.0) ms = 0.0;
  const std::size_t bin =
      std::min(bins_.size() - 1, static_cast<std::size_t>(std::floor(ms / kBinMs)));
  ++bins_[bin];
  ++count_;
  sum_ms_ += ms;
}

void FrameTimeHistogram::clear() {
  std::fill(bins_.begin(), bins_.end(), 0u);
  count_ = 0;
  sum_ms_ = 0.0;
}

double FrameTimeHistogram::percentileMs(double q) const {
  if (count_ == 0) return 0.0;
  const auto rank =
      static_cast<std::int64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::int64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::int64_t>(rank, 1)) return static_cast<double>(i + 1) * kBinMs;
  }
  return static_cast<double>(bins_.size()) * kBinMs;
}

std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size_pages = 0, resident_pages = 0;
  if (!(statm >> size_pages >> resident_pages)) return 0;
  return resident_pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

}  // namespace skin
