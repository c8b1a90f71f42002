// --program-cache / --no-program-cache: what each command configures, and the kiosk's default
// folder from systemd's $CACHE_DIRECTORY, else $XDG_CACHE_HOME, else $HOME.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "app/program_cache_option.hpp"
#include "gl/program_binary_cache.hpp"

namespace skin {
namespace {

namespace fs = std::filesystem;

EnvironmentLookup environmentOf(std::map<std::string, std::string> values) {
  return [values](const char* name) -> const char* {
    const auto it = values.find(name);
    return it == values.end() ? nullptr : it->second.c_str();
  };
}

TEST(DefaultProgramCacheFolder, SystemdFirstThenXdgThenHome) {
  EXPECT_EQ(
      defaultProgramCacheFolder(environmentOf(
          {{"CACHE_DIRECTORY", "/var/cache/skin"}, {"XDG_CACHE_HOME", "/x"}, {"HOME", "/home/k"}})),
      fs::path("/var/cache/skin"));
  EXPECT_EQ(
      defaultProgramCacheFolder(environmentOf({{"CACHE_DIRECTORY", "/var/cache/a:/var/cache/b"}})),
      fs::path("/var/cache/a"));
  EXPECT_EQ(
      defaultProgramCacheFolder(environmentOf({{"XDG_CACHE_HOME", "/x"}, {"HOME", "/home/k"}})),
      fs::path("/x/skin-es"));
  EXPECT_EQ(defaultProgramCacheFolder(environmentOf({{"XDG_CACHE_HOME", ""}, {"HOME", "/home/k"}})),
            fs::path("/home/k/.cache/skin-es"));
  EXPECT_EQ(defaultProgramCacheFolder(environmentOf({})), std::nullopt);
}

// An app with a render-like and a kiosk-like subcommand, parsed from `args`.
std::optional<fs::path> configuredAfter(std::vector<std::string> args) {
  CLI::App app{"test"};
  CLI::App* render = app.add_subcommand("render");
  CLI::App* kiosk = app.add_subcommand("kiosk");
  addProgramCacheOption(*render, ProgramCacheDefault::kOff, environmentOf({{"HOME", "/home/k"}}));
  addProgramCacheOption(*kiosk, ProgramCacheDefault::kUserCacheFolder,
                        environmentOf({{"HOME", "/home/k"}}));
  // A stale configuration the parse must replace.
  ProgramBinaryCache::configure(fs::path("/stale"));
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  app.parse(reversed);
  const auto folder = ProgramBinaryCache::folder();
  ProgramBinaryCache::configure(std::nullopt);
  return folder;
}

TEST(ProgramCacheOption, RenderIsOffUnlessGivenAFolder) {
  EXPECT_EQ(configuredAfter({"render"}), std::nullopt);
  EXPECT_EQ(configuredAfter({"render", "--program-cache", "/tmp/pc"}), fs::path("/tmp/pc"));
  EXPECT_EQ(configuredAfter({"render", "--no-program-cache"}), std::nullopt);
}

TEST(ProgramCacheOption, KioskCachesInTheUserFolderByDefault) {
  EXPECT_EQ(configuredAfter({"kiosk"}), fs::path("/home/k/.cache/skin-es"));
  EXPECT_EQ(configuredAfter({"kiosk", "--program-cache", "/srv/pc"}), fs::path("/srv/pc"));
  EXPECT_EQ(configuredAfter({"kiosk", "--no-program-cache"}), std::nullopt);
}

TEST(ProgramCacheOption, FolderAndNoCacheExcludeEachOther) {
  EXPECT_THROW(configuredAfter({"kiosk", "--program-cache", "/srv/pc", "--no-program-cache"}),
               CLI::ExcludesError);
}

}  // namespace
}  // namespace skin
