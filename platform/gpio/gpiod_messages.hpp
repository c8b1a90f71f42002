// The parts of the libgpiod backends' one-line errors that do not depend on the library's
// version: errno by name and text, and the hints a user acts on (permissions, a missing chip, a
// busy line). Shared by gpiod_v1_backend.cpp and gpiod_v2_backend.cpp so both say the same.
#pragma once

#include <string>

namespace skin {

// "EBUSY: Device or resource busy"
std::string errnoText(int err);

// After a chip failed to open: what to do about EACCES/EPERM and ENOENT, "" otherwise.
std::string chipOpenHint(int err);

// After a request failed with EBUSY: who holds the line (`holder` may be null or empty).
std::string lineBusyHint(const char* holder);

// After a request with a bias failed with EINVAL: kernels before 5.5 know no bias flags.
std::string biasRejectedHint();

// An event fd polled with POLLERR, POLLHUP or POLLNVAL in `revents`: the chip is gone.
std::string chipWentAwayText(short revents);

// `call` (the library's event read) failed with `err` on the line `label`; ENODEV says the chip
// was removed.
std::string eventReadFailedText(const std::string& label, const char* call, int err);

// A zero-timeout poll of a line's event fd, EINTR retried: kReady when an edge is queued (a read
// will not block), kEmpty when none is, kLost with the reason in *error (prefixed by `label`)
// when the poll failed or the chip went away. Both backends drain their queues this way.
enum class EventFdState { kReady, kEmpty, kLost };
EventFdState pollEventFd(int fd, const std::string& label, std::string* error);

}  // namespace skin
