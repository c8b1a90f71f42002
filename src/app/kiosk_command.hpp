// `skinrender kiosk`: the long-running display loop of a kiosk board (see kiosk_loop.hpp).
#pragma once

#include <CLI/CLI.hpp>

#include "kiosk/kiosk_loop.hpp"

namespace skin {

void addKioskOptions(CLI::App& command, KioskOptions* options);
// Installs the SIGINT/SIGTERM/SIGHUP handlers and runs the loop; returns the exit code.
int runKioskCommand(const KioskOptions& options);

}  // namespace skin
