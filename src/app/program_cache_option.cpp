#include "app/program_cache_option.hpp"

#include <memory>
#include <string>

#include "gl/program_binary_cache.hpp"

namespace skin {

std::optional<std::filesystem::path> defaultProgramCacheFolder(
    const EnvironmentLookup& environment) {
  const auto value = [&](const char* name) -> std::string {
    const char* text = environment(name);
    return text ? text : "";
  };
  if (std::string systemd = value("CACHE_DIRECTORY"); !systemd.empty()) {
    // systemd joins several CacheDirectory= entries with ':'; the first is the unit's own.
    return std::filesystem::path(systemd.substr(0, systemd.find(':')));
  }
  if (std::string xdg = value("XDG_CACHE_HOME"); !xdg.empty())
    return std::filesystem::path(xdg) / "skin-es";
  if (std::string home = value("HOME"); !home.empty())
    return std::filesystem::path(home) / ".cache" / "skin-es";
  return std::nullopt;
}

void addProgramCacheOption(CLI::App& command, ProgramCacheDefault when_absent,
                           EnvironmentLookup environment) {
  struct Choice {
    std::string folder;
    bool disabled = false;
  };
  // Shared with the callbacks, which outlive this call as long as `command` does.
  auto choice = std::make_shared<Choice>();
  const char* default_text = when_absent == ProgramCacheDefault::kOff
                                 ? "off"
                                 : "$CACHE_DIRECTORY, else $XDG_CACHE_HOME/skin-es, else "
                                   "~/.cache/skin-es";
  CLI::Option* folder =
      command
          .add_option("--program-cache", choice->folder,
                      "Keep linked shader programs (glProgramBinary) in this folder, so later "
                      "start-ups skip compiling")
          ->type_name("DIR")
          ->default_str(default_text);
  command
      .add_flag_callback(
          "--no-program-cache", [choice] { choice->disabled = true; },
          "Compile every shader from source, using no program cache")
      ->excludes(folder);
  command.final_callback([choice, when_absent, environment] {
    if (choice->disabled) {
      ProgramBinaryCache::configure(std::nullopt);
    } else if (!choice->folder.empty()) {
      ProgramBinaryCache::configure(std::filesystem::path(choice->folder));
    } else if (when_absent == ProgramCacheDefault::kUserCacheFolder) {
      ProgramBinaryCache::configure(defaultProgramCacheFolder(environment));
    } else {
      ProgramBinaryCache::configure(std::nullopt);
    }
  });
}

}  // namespace skin
