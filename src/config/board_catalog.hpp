// Finding board configs. `--board path/to/file.json` reads that file; `--board NAME` searches,
// in order, the board folders (a site's overrides in /etc/skin-es/boards, then the installed
// data folder, <datadir>/skin-es/boards) and then the shipped board_configs/*.json, which are
// embedded into the binary at build time (cmake/embed_board_configs.py) so a name works from any
// folder and before anything is installed. SKIN_BOARD_PATH (folders separated by ':') replaces
// the list of folders; the embedded boards are always searched last.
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

// The names of the embedded boards.
std::vector<std::string> shippedBoardNames();
// Every shipped board, parsed (a broken shipped file throws ConfigError; a test checks them all).
std::vector<BoardConfig> shippedBoards();

// The *.json files in `dir`, sorted; throws ConfigError when `dir` cannot be read.
std::vector<std::string> listBoardFiles(const std::string& dir);

// The board files a site edits; searched first.
inline constexpr const char* kBoardOverrideDir = "/etc/skin-es/boards";
// The installed data folder (${CMAKE_INSTALL_FULL_DATADIR}/skin-es/boards, set at configure).
std::string installedBoardDir();
// SKIN_BOARD_PATH split at ':' (empty entries dropped) when it is set, even to "" (no folder),
// else {kBoardOverrideDir, installedBoardDir()}.
std::vector<std::string> boardSearchDirs();

// A board found by name, and where: a file in a search folder or the embedded copy.
struct FoundBoard {
  BoardConfig board;
  std::string origin;                 // the file's path, or "built in"
  std::vector<std::string> shadowed;  // later copies of the same name it hides, in search order
};
// Every board of `dirs` and the embedded ones, sorted by name, each name once: the first in
// search order wins. Every *.json entry of a folder is read through loadBoardConfig (size cap,
// kind check); one that does not parse, whose file name is not a board name, or whose "name"
// differs from its file name throws ConfigError naming the file. A missing folder is passed
// over; one that exists and cannot be listed throws.
std::vector<FoundBoard> findAllBoards(const std::vector<std::string>& dirs);

// A path when it contains '/' or ends in ".json"; otherwise a board name.
bool isBoardPath(const std::string& name_or_path);
// Reads the file, or the first <dir>/NAME.json of `dirs` that exists (a broken one is an error,
// not passed over), or the embedded copy. A name must be a plain board name
// ([a-z0-9][a-z0-9_-]*, at most 64: no '/', no ".."). Throws ConfigError naming the boards there
// are when the name is unknown.
BoardConfig resolveBoardConfig(const std::string& name_or_path,
                               const std::vector<std::string>& dirs);
// The same with boardSearchDirs().
BoardConfig resolveBoardConfig(const std::string& name_or_path);

}  // namespace skin
