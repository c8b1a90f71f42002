#include "platform/gpio/line_source.hpp"

#include <cerrno>
#include <cstdlib>
#include <ctime>

namespace skin {

namespace {

int64_t clockNs(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return int64_t{ts.tv_sec} * 1000000000 + ts.tv_nsec;
}

}  // namespace

const char* gpioLineBiasName(GpioLineBias b) {
  switch (b) {
    case GpioLineBias::kAsIs:
      return "as-is";
    case GpioLineBias::kDisabled:
      return "disabled";
    case GpioLineBias::kPullUp:
      return "pull-up";
    case GpioLineBias::kPullDown:
      return "pull-down";
  }
  return "?";
}

std::string GpioLineId::describe() const {
  return by_name ? "\"" + name + "\"" : std::to_string(offset);
}

int64_t monotonicNowNs() {
  return clockNs(CLOCK_MONOTONIC);
}
int64_t realtimeNowNs() {
  return clockNs(CLOCK_REALTIME);
}

const char* errnoName(int err) {
  switch (err) {
    case 0:
      return "no error";
    case EPERM:
      return "EPERM";
    case ENOENT:
      return "ENOENT";
    case EIO:
      return "EIO";
    case ENXIO:
      return "ENXIO";
    case EBADF:
      return "EBADF";
    case EAGAIN:
      return "EAGAIN";
    case ENOMEM:
      return "ENOMEM";
    case EACCES:
      return "EACCES";
    case EBUSY:
      return "EBUSY";
    case ENODEV:
      return "ENODEV";
    case ENOTDIR:
      return "ENOTDIR";
    case EINVAL:
      return "EINVAL";
    case EMFILE:
      return "EMFILE";
    case ENOTTY:
      return "ENOTTY";
    case ENOSYS:
      return "ENOSYS";
    case EOPNOTSUPP:
      return "EOPNOTSUPP";
    default:
      return "errno";
  }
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
