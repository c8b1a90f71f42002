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

// What the kiosk loop caught, by where it came from: a GL error (or a reported context reset)
// in a frame, a lost context or failed platform call, a dump (its read-back included), a SIGHUP
// reload of the board that was refused, anything else a frame threw, a scene that a SIGHUP
// found changed and could not load (the old one stays). The stats file names them as
// kioskErrorKindName() does, under "errors".
enum class KioskErrorKind { kGl, kPlatform, kDump, kReload, kOther, kScene };
inline constexpr int kKioskErrorKinds = 6;
// "gl", "platform", "dump", "reload", "other", "scene"
const char* kioskErrorKindName(KioskErrorKind kind);

// Counts every error, and keeps the log to one line per kind per period: a kiosk that meets the
// same fault every frame for a week must not fill the journal, while the count still grows.
class KioskErrorLog {
 public:
  explicit KioskErrorLog(double period_s = 60.0) : period_s_(period_s) {}

  // Counts one error at `now_s` (any clock that only goes forwards). Returns the line to log:
  // `what`, with how many of this kind were counted and not logged since the last line; "" while
  // this kind has logged within the period, unless `always_log` (a request a person made, such
  // as a SIGHUP, is answered every time; it still restarts the period).
  std::string record(KioskErrorKind kind, const std::string& what, double now_s,
                     bool always_log = false);

  std::int64_t count(KioskErrorKind kind) const { return kinds_[static_cast<int>(kind)].count; }

 private:
  struct Kind {
    std::int64_t count = 0;
    std::int64_t unlogged = 0;  // counted since the last line
    bool logged = false;
    double last_logged_s = 0.0;
  };
  double period_s_;
  Kind kinds_[kKioskErrorKinds];
};

}  // namespace skin
