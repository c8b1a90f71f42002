// Finding board configs: the shipped board_configs/*.json are embedded into the binary at build
// time (cmake/embed_board_configs.py), so `--board generic-mesa` works from any folder, while
// `--board path/to/file.json` reads that file.
#pragma once

#include <string>
#include <vector>

#include "config/board_config.hpp"

namespace skin {

struct EmbeddedBoardConfig {
  const char* name;  // "generic-mesa"
  const char* path;  // "board_configs/generic-mesa.json", for error messages
  const char* json;
};

// Generated from board_configs/ at build time, sorted by name.
const std::vector<EmbeddedBoardConfig>& embeddedBoardConfigs();

// The names `--board` accepts without a path.
std::vector<std::string> shippedBoardNames();
// Every shipped board, parsed (a broken shipped file throws ConfigError; a test checks them all).
std::vector<BoardConfig> shippedBoards();

// The *.json files in `dir`, sorted; throws ConfigError when `dir` cannot be read.
std::vector<std::string> listBoardFiles(const std::string& dir);

// A path when it contains '/' or ends in ".json"; otherwise the name of a shipped board.
bool isBoardPath(const std::string& name_or_path);
// Reads the file, or parses the embedded copy of a shipped board; throws ConfigError naming the
// shipped boards when the name is unknown.
BoardConfig resolveBoardConfig(const std::string& name_or_path);

}  // namespace skin
