#include "platform/systemd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace skin {

bool systemdNotify(const std::string& state) {
  const char* path = std::getenv("NOTIFY_SOCKET");
  if (path == nullptr || path[0] == '\0') return false;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::size_t length = std::strlen(path);
  if ((path[0] != '/' && path[0] != '@') || length >= sizeof address.sun_path) return false;
  std::memcpy(address.sun_path, path, length);
  if (path[0] == '@') address.sun_path[0] = '\0';  // an abstract socket
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  const socklen_t size = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + length);
  const ssize_t sent = sendto(fd, state.data(), state.size(), MSG_NOSIGNAL,
                              reinterpret_cast<const sockaddr*>(&address), size);
  close(fd);
  return sent == static_cast<ssize_t>(state.size());
}

bool systemdNotifyReady(const std::string& status) {
  return systemdNotify("READY=1\nSTATUS=" + status);
}

bool systemdNotifyStatus(const std::string& status) {
  return systemdNotify("STATUS=" + status);
}

std::int64_t systemdWatchdogUs() {
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (usec == nullptr) return 0;
  if (const char* pid = std::getenv("WATCHDOG_PID")) {
    if (std::strtol(pid, nullptr, 10) != static_cast<long>(getpid())) return 0;
  }
  const long long value = std::strtoll(usec, nullptr, 10);
  return value > 0 ? value : 0;
}

bool systemdNotifyWatchdog() {
  const std::int64_t period_us = systemdWatchdogUs();
  if (period_us == 0) return false;
  using Clock = std::chrono::steady_clock;
  static Clock::time_point last_sent{};
  const Clock::time_point now = Clock::now();
  if (last_sent != Clock::time_point{} &&
      now - last_sent < std::chrono::microseconds(period_us / 4)) {
    return false;
  }
  last_sent = now;
  return systemdNotify("WATCHDOG=1");
}

}  // namespace skin
