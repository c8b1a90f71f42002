// `--program-cache DIR` / `--no-program-cache`: where Program keeps linked binaries
// (gl/program_binary_cache.hpp). The kiosk caches by default, so a board that boots every day
// compiles its shaders once; render and bench compile from source unless told otherwise, so a
// measurement or a test never depends on what an earlier run left behind.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>

#include <CLI/CLI.hpp>

namespace skin {

// What a command does when neither option is given.
enum class ProgramCacheDefault {
  kOff,              // render, bench
  kUserCacheFolder,  // the kiosk: defaultProgramCacheFolder()
};

using EnvironmentLookup = std::function<const char*(const char* name)>;

// $CACHE_DIRECTORY (systemd's CacheDirectory=; the first when it lists several), else
// $XDG_CACHE_HOME/skin-es, else $HOME/.cache/skin-es; nullopt when none is set.
std::optional<std::filesystem::path> defaultProgramCacheFolder(
    const EnvironmentLookup& environment = [](const char* name) { return std::getenv(name); });

// Adds both options to `command` and, once `command` has been parsed, configures the
// process-wide ProgramBinaryCache from them (or from `when_absent`). It sets `command`'s
// final_callback (run at the end of a parse that chose `command`), which the command must not
// set itself (nor callback(), its alias).
void addProgramCacheOption(
    CLI::App& command, ProgramCacheDefault when_absent,
    EnvironmentLookup environment = [](const char* name) { return std::getenv(name); });

}  // namespace skin
