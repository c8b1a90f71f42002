#include "kiosk/kiosk_stats.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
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

bool writeFileAtomically(const std::string& path, const std::string& text, std::string* error) {
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = temporary + ": open failed (" + std::strerror(errno) + ")";
    return false;
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      *error = temporary + ": write failed (" + std::strerror(n < 0 ? errno : ENOSPC) + ")";
      ::close(fd);
      std::remove(temporary.c_str());
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    *error = temporary + ": close failed (" + std::strerror(errno) + ")";
    std::remove(temporary.c_str());
    return false;
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    *error = path + ": rename into place failed (" + std::strerror(errno) + ")";
    std::remove(temporary.c_str());
    return false;
  }
  return true;
}

}  // namespace skin
