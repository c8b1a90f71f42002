// systemd's service notification (sd_notify(3)) for Type=notify units: READY=1 once the first
// frame is on screen, WATCHDOG=1 keep-alives from the frame loop (a GPU hang inside the swap
// stops them and WatchdogSec= restarts the unit), STATUS= lines for `systemctl status`. The
// datagram protocol on $NOTIFY_SOCKET is systemd's documented stable interface, so this speaks
// it directly rather than linking libsystemd. Outside a notify unit every call does nothing.
#pragma once

#include <cstdint>
#include <string>

namespace skin {

// Sends `state` ("READY=1\nSTATUS=...") to $NOTIFY_SOCKET; false when there is none or the
// send failed.
bool systemdNotify(const std::string& state);
bool systemdNotifyReady(const std::string& status);
bool systemdNotifyStatus(const std::string& status);
// WATCHDOG=1, at most once per quarter of $WATCHDOG_USEC (every call otherwise does nothing),
// so it may be called every frame.
bool systemdNotifyWatchdog();
// $WATCHDOG_USEC when it is meant for this process ($WATCHDOG_PID unset or ours), else 0.
std::int64_t systemdWatchdogUs();

}  // namespace skin
