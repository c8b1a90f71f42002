#include "kiosk/kiosk_stats.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

const char* kioskErrorKindName(KioskErrorKind kind) {
  switch (kind) {
    case KioskErrorKind::kGl:
      return "gl";
    case KioskErrorKind::kPlatform:
      return "platform";
    case KioskErrorKind::kDump:
      return "dump";
    case KioskErrorKind::kReload:
      return "reload";
    case KioskErrorKind::kOther:
      return "other";
    case KioskErrorKind::kScene:
      return "scene";
  }
  return "?";
}

std::string KioskErrorLog::record(KioskErrorKind kind, const std::string& what, double now_s,
                                  bool always_log) {
  Kind& k = kinds_[static_cast<int>(kind)];
  ++k.count;
  if (!always_log && k.logged && now_s - k.last_logged_s < period_s_) {
    ++k.unlogged;
    return "";
  }
  std::string line = what + " [" + kioskErrorKindName(kind) + " errors: " + std::to_string(k.count);
  if (k.unlogged > 0) line += ", " + std::to_string(k.unlogged) + " not logged since the last line";
  char period[32];
  std::snprintf(period, sizeof period, "%g", period_s_);
  line += std::string("; at most one line of a kind per ") + period + " s]";
  k.logged = true;
  k.last_logged_s = now_s;
  k.unlogged = 0;
  return line;
}

std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size_pages = 0, resident_pages = 0;
  if (!(statm >> size_pages >> resident_pages)) return 0;
  return resident_pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

}  // namespace skin
