#include "platform/gpio/gpiod_messages.hpp"

#include <poll.h>

#include <cerrno>
#include <cstring>

#include "platform/gpio/line_source.hpp"

namespace skin {

std::string errnoText(int err) {
  return std::string(errnoName(err)) + ": " + std::strerror(err);
}

std::string chipOpenHint(int err) {
  if (err == EACCES || err == EPERM) {
    return ": permission denied; add the user to the group owning /dev/gpiochip* (often "
           "'gpio') or install a udev rule";
  }
  if (err == ENOENT) return ": no such chip (gpiodetect lists the chips)";
  return "";
}

std::string lineBusyHint(const char* holder) {
  return std::string(": line busy, already requested by ") +
         (holder != nullptr && *holder ? std::string("'") + holder + "'"
                                       : std::string("another consumer")) +
         " (gpioinfo shows it)";
}

std::string biasRejectedHint() {
  return ": the kernel rejected the flags; bias needs Linux 5.5 or later, try \"bias\": "
         "\"as-is\"";
}

std::string chipWentAwayText(short revents) {
  return std::string("the GPIO chip went away (event fd reports ") +
         (revents & POLLNVAL  ? "POLLNVAL"
          : revents & POLLHUP ? "POLLHUP"
                              : "POLLERR") +
         "; chip removed while running?)";
}

std::string eventReadFailedText(const std::string& label, const char* call, int err) {
  return label + ": cannot read events (" + call + ": " + errnoText(err) +
         (err == ENODEV ? "; chip removed while running" : "") + ")";
}

EventFdState pollEventFd(int fd, const std::string& label, std::string* error) {
  for (;;) {
    pollfd pfd{fd, POLLIN, 0};
    const int ready = poll(&pfd, 1, 0);
    if (ready < 0) {
      if (errno == EINTR) continue;
      *error = label + ": poll on the event fd failed (" + errnoText(errno) + ")";
      return EventFdState::kLost;
    }
    if (ready == 0) return EventFdState::kEmpty;
    if (pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) {
      *error = label + ": " + chipWentAwayText(pfd.revents);
      return EventFdState::kLost;
    }
    return EventFdState::kReady;
  }
}

}  // namespace skin
