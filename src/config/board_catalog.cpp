#include "config/board_catalog.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace skin {

std::vector<std::string> shippedBoardNames() {
  std::vector<std::string> names;
  for (const EmbeddedBoardConfig& b : embeddedBoardConfigs()) names.emplace_back(b.name);
  return names;
}

std::vector<BoardConfig> shippedBoards() {
  std::vector<BoardConfig> boards;
  for (const EmbeddedBoardConfig& b : embeddedBoardConfigs()) {
    boards.push_back(parseBoardConfig(b.json, std::string(b.path) + " (built in)"));
  }
  return boards;
}

std::vector<std::string> listBoardFiles(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) throw ConfigError(dir + ": cannot list board configs: " + ec.message());
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : it) {
    if (entry.path().extension() == ".json" && entry.is_regular_file(ec)) {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool isBoardPath(const std::string& name_or_path) {
  const std::string ext = ".json";
  return name_or_path.find('/') != std::string::npos ||
         (name_or_path.size() >= ext.size() &&
          name_or_path.compare(name_or_path.size() - ext.size(), ext.size(), ext) == 0);
}

BoardConfig resolveBoardConfig(const std::string& name_or_path) {
  if (isBoardPath(name_or_path)) return loadBoardConfig(name_or_path);
  for (const EmbeddedBoardConfig& b : embeddedBoardConfigs()) {
    if (name_or_path == b.name)
      return parseBoardConfig(b.json, std::string(b.path) + " (built in)");
  }
  std::string names;
  for (const std::string& n : shippedBoardNames()) names += (names.empty() ? "" : ", ") + n;
  throw ConfigError("--board " + name_or_path + ": no shipped board of that name (shipped: " +
                    names + "; or give a path to a .json file)");
}

}  // namespace skin
