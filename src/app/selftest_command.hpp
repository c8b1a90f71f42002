// `skinrender selftest`: the smoke test a board integrator runs on a new board image. Options,
// and the named steps that run the checks of src/selftest/.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "setup/settings_resolver.hpp"

namespace skin {

struct SelftestOptions {
  SetupRequest setup;  // --board, --preset, --platform
  std::string junit;   // --junit FILE: a JUnit XML report, written atomically
  bool verbose = false;
};

void addSelftestOptions(CLI::App& command, SelftestOptions* options);
// 0 when every check passed, 1 when one failed (or GL/platform failed), 2 for bad input.
int runSelftestCommand(const SelftestOptions& options);

}  // namespace skin
