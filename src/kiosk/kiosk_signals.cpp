#include "kiosk/kiosk_signals.hpp"

#include <csignal>

namespace skin {
namespace {

static_assert(std::atomic<bool>::is_always_lock_free, "signal handlers need lock-free flags");
static_assert(std::atomic<int>::is_always_lock_free, "signal handlers need lock-free flags");

struct sigaction g_previous[3];
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};

void onSignal(int signal) {
  KioskSignals& s = kioskSignals();
  if (signal == SIGHUP) {
    s.reload.store(true);
  } else {
    s.stop_signal.store(signal);
    s.stop.store(true);
  }
}

}  // namespace

KioskSignals& kioskSignals() {
  static KioskSignals signals;
  return signals;
}

KioskSignalHandlers::KioskSignalHandlers() {
  kioskSignals().stop.store(false);
  kioskSignals().reload.store(false);
  kioskSignals().stop_signal.store(0);
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &action, &g_previous[i]);
}

KioskSignalHandlers::~KioskSignalHandlers() {
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &g_previous[i], nullptr);
}

}  // namespace skin
