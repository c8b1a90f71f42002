// SIGINT/SIGTERM ask the kiosk to stop after the current frame; SIGHUP asks it to re-read the
// board config at the next frame boundary. The handlers only set lock-free atomic flags.
#pragma once

#include <atomic>

namespace skin {

struct KioskSignals {
  std::atomic<bool> stop{false};
  std::atomic<bool> reload{false};
  std::atomic<int> stop_signal{0};  // which signal asked to stop
};

KioskSignals& kioskSignals();

// Installs the handlers (sigaction, SA_RESTART off so a sleep or a flip wait returns) and
// restores the previous ones when the guard goes.
class KioskSignalHandlers {
 public:
  KioskSignalHandlers();
  ~KioskSignalHandlers();
  KioskSignalHandlers(const KioskSignalHandlers&) = delete;
  KioskSignalHandlers& operator=(const KioskSignalHandlers&) = delete;
};

}  // namespace skin
