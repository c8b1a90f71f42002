// `--board NAME` and `skinrender boards` search the board folders (/etc/skin-es/boards, then the
// installed data folder, or SKIN_BOARD_PATH) before the embedded boards: the first folder that
// has NAME.json wins, a file that does not parse is an error naming it (never passed over), and
// every file is read as a hostile one (size cap, kind check, plain names).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/board_catalog.hpp"
#include "config/board_config.hpp"
#include "skinrender_child.hpp"

namespace skin {
namespace {

namespace fs = std::filesystem;
using test::ChildRun;
using test::runSkinrender;

std::string embeddedJson(const std::string& name) {
  for (const EmbeddedBoardConfig& b : embeddedBoardConfigs()) {
    if (b.name == name) return b.json;
  }
  ADD_FAILURE() << name << " is not embedded";
  return "{}";
}

int lineCount(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

class BoardSearch : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("skin_board_search_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(site_);
    fs::create_directories(data_);
    unsetenv("SKIN_BOARD_PATH");
  }
  void TearDown() override {
    unsetenv("SKIN_BOARD_PATH");
    fs::remove_all(root_);
  }
  // generic-mesa's file under another name and description, as a site would write one.
  static void writeBoard(const fs::path& dir, const std::string& name,
                         const std::string& description) {
    nlohmann::ordered_json board = nlohmann::ordered_json::parse(embeddedJson("generic-mesa"));
    board["name"] = name;
    board["description"] = description;
    std::ofstream(dir / (name + ".json")) << board.dump(2);
  }
  static std::string file(const fs::path& dir, const std::string& name) {
    return (dir / (name + ".json")).string();
  }
  std::vector<std::string> dirs() const { return {site_.string(), data_.string()}; }

  fs::path root_ = fs::temp_directory_path() / ("skin_board_search_" + std::to_string(getpid()));
  fs::path site_ = root_ / "etc";
  fs::path data_ = root_ / "share";
};

const FoundBoard* findNamed(const std::vector<FoundBoard>& boards, const std::string& name) {
  for (const FoundBoard& b : boards) {
    if (b.board.name == name) return &b;
  }
  return nullptr;
}

TEST_F(BoardSearch, AFolderBoardShadowsTheEmbeddedOne) {
  writeBoard(site_, "rpi5", "the site's Pi 5");
  const BoardConfig board = resolveBoardConfig("rpi5", dirs());
  EXPECT_EQ(board.description, "the site's Pi 5");
  EXPECT_EQ(board.source, file(site_, "rpi5"));
  const std::vector<FoundBoard> all = findAllBoards(dirs());
  ASSERT_EQ(all.size(), embeddedBoardConfigs().size()) << "a shadowing board adds no name";
  const FoundBoard* rpi5 = findNamed(all, "rpi5");
  ASSERT_NE(rpi5, nullptr);
  EXPECT_EQ(rpi5->origin, file(site_, "rpi5"));
  EXPECT_EQ(rpi5->shadowed, std::vector<std::string>{"built in"});
  const FoundBoard* rpi4 = findNamed(all, "rpi4");
  ASSERT_NE(rpi4, nullptr);
  EXPECT_EQ(rpi4->origin, "built in");
  EXPECT_TRUE(rpi4->shadowed.empty());
}

TEST_F(BoardSearch, TheFirstFolderInTheListWins) {
  writeBoard(site_, "museum", "edited by the site");
  writeBoard(data_, "museum", "as installed");
  writeBoard(data_, "lobby", "only installed");
  EXPECT_EQ(resolveBoardConfig("museum", dirs()).description, "edited by the site");
  EXPECT_EQ(resolveBoardConfig("museum", {data_.string(), site_.string()}).description,
            "as installed");
  EXPECT_EQ(resolveBoardConfig("lobby", dirs()).source, file(data_, "lobby"));
  const std::vector<FoundBoard> all = findAllBoards(dirs());
  EXPECT_EQ(all.size(), embeddedBoardConfigs().size() + 2);
  const FoundBoard* museum = findNamed(all, "museum");
  ASSERT_NE(museum, nullptr);
  EXPECT_EQ(museum->origin, file(site_, "museum"));
  EXPECT_EQ(museum->shadowed, std::vector<std::string>{file(data_, "museum")});
  for (std::size_t i = 1; i < all.size(); ++i) EXPECT_LT(all[i - 1].board.name, all[i].board.name);
}

TEST_F(BoardSearch, ABrokenFileIsAnErrorNamingItNotPassedOver) {
  writeBoard(data_, "rpi5", "a good copy further down the list");
  std::ofstream(file(site_, "rpi5")) << "{\"name\": \"rpi5\", ";
  try {
    resolveBoardConfig("rpi5", dirs());
    FAIL() << "the broken file was passed over";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file(site_, "rpi5") + ":", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_THROW(findAllBoards(dirs()), ConfigError);
  // A name's own files are all `--board NAME` reads: another board still resolves.
  EXPECT_EQ(resolveBoardConfig("rpi4", dirs()).source, "board_configs/rpi4.json (built in)");
}

TEST_F(BoardSearch, AFileIsNamedForItsBoard) {
  nlohmann::ordered_json board = nlohmann::ordered_json::parse(embeddedJson("generic-mesa"));
  board["name"] = "lobby";
  std::ofstream(file(site_, "museum")) << board.dump(2);
  try {
    resolveBoardConfig("museum", dirs());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), (file(site_, "museum") +
                            ": name: \"lobby\" does not match the file name (a board NAME lives "
                            "in NAME.json)")
                               .c_str());
  }
  fs::remove(file(site_, "museum"));
  writeBoard(site_, "lobby", "");
  fs::rename(file(site_, "lobby"), site_ / "Lobby Hall.json");
  try {
    findAllBoards(dirs());
    FAIL() << "a file whose name is no board name was listed or passed over";
  } catch (const ConfigError& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind((site_ / "Lobby Hall.json").string() + ": not a board", 0), 0u)
        << e.what();
  }
}

TEST_F(BoardSearch, NamesArePlain) {
  writeBoard(root_, "outside", "a board beside the search folders");
  for (const std::string name : {"..", ".", "", "Rpi5", "rpi 5", "-rpi5", "..outside"}) {
    try {
      resolveBoardConfig(name, dirs());
      FAIL() << "'" << name << "' was taken as a board name";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(": not a board name"), std::string::npos) << e.what();
    }
  }
  // A '/' makes it a path, read as given (not looked up in the folders).
  EXPECT_EQ(resolveBoardConfig(site_.string() + "/../outside.json", dirs()).name, "outside");
}

// What a folder holds is read as hostile input: nothing blocks, nothing is passed over.
TEST_F(BoardSearch, EntriesThatAreNotBoardFilesAreErrors) {
  ASSERT_EQ(::mkfifo(file(site_, "fifo").c_str(), 0600), 0);
  fs::create_symlink(root_ / "nowhere.json", file(data_, "ghost"));
  fs::create_directory(data_ / "folder.json");
  {
    std::ofstream big(file(root_, "big"));
    big << std::string(kMaxBoardFileBytes + 1, ' ');
  }
  for (const std::string name : {"fifo", "ghost", "folder"}) {
    EXPECT_THROW(resolveBoardConfig(name, dirs()), ConfigError) << name;
  }
  EXPECT_THROW(findAllBoards({site_.string()}), ConfigError) << "the FIFO";
  EXPECT_THROW(findAllBoards({data_.string()}), ConfigError) << "the dangling link, the folder";
  fs::create_directories(root_ / "big_only");
  fs::rename(file(root_, "big"), file(root_ / "big_only", "big"));
  try {
    findAllBoards({(root_ / "big_only").string()});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("limit for a board file"), std::string::npos) << e.what();
  }
}

TEST_F(BoardSearch, AMissingFolderIsPassedOverAFileInItsPlaceIsNot) {
  const std::vector<FoundBoard> all = findAllBoards({(root_ / "none").string()});
  EXPECT_EQ(all.size(), embeddedBoardConfigs().size());
  std::ofstream(root_ / "plain") << "x";
  EXPECT_THROW(findAllBoards({(root_ / "plain").string()}), ConfigError);
}

TEST_F(BoardSearch, AnUnknownNameSaysWhatEachFolderHas) {
  writeBoard(site_, "museum", "");
  try {
    resolveBoardConfig("lobby", dirs());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--board lobby: no board of that name (" + site_.string() +
                  ": museum; built in: generic-mesa, imx8mp, jetson-orin-nano, rk3588, rpi4, "
                  "rpi5; or give a path to a .json file)");
  }
}

TEST_F(BoardSearch, TheEnvironmentReplacesTheFolderList) {
  EXPECT_EQ(boardSearchDirs(),
            (std::vector<std::string>{"/etc/skin-es/boards", installedBoardDir()}));
  EXPECT_TRUE(fs::path(installedBoardDir()).is_absolute()) << installedBoardDir();
  EXPECT_EQ(fs::path(installedBoardDir()).filename(), "boards");
  setenv("SKIN_BOARD_PATH", (site_.string() + "::" + data_.string() + ":").c_str(), 1);
  EXPECT_EQ(boardSearchDirs(), dirs()) << "empty entries are dropped";
  setenv("SKIN_BOARD_PATH", "", 1);
  EXPECT_TRUE(boardSearchDirs().empty()) << "set but empty: the embedded boards only";
  writeBoard(data_, "museum", "from the environment's folder");
  setenv("SKIN_BOARD_PATH", data_.string().c_str(), 1);
  EXPECT_EQ(resolveBoardConfig("museum").description, "from the environment's folder");
}

// The same through the program: `boards` says where each board came from, `--board NAME`
// (here gpio-check's, which needs no GL) finds a folder's board, a broken file is exit 2.
TEST_F(BoardSearch, TheProgramListsAndResolvesThroughTheFolders) {
  writeBoard(site_, "museum", "the museum's kiosk");
  writeBoard(data_, "generic-mesa", "installed copy");
  setenv("SKIN_BOARD_PATH", (site_.string() + ":" + data_.string()).c_str(), 1);
  ChildRun r = runSkinrender({"boards"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("museum: the museum's kiosk\n  from " + file(site_, "museum") + "\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("generic-mesa: installed copy\n  from " + file(data_, "generic-mesa") +
                          " (shadows built in)\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("rpi4: "), std::string::npos);
  EXPECT_NE(r.output.find("\n  from built in\n"), std::string::npos) << r.output;

  r = runSkinrender({"gpio-check", "--board", "museum"});
  EXPECT_EQ(r.exit_code, 0) << r.output;

  std::ofstream(file(site_, "museum")) << "[";
  r = runSkinrender({"gpio-check", "--board", "museum"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(file(site_, "museum") + ":"), std::string::npos) << r.output;
  r = runSkinrender({"boards"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lineCount(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(file(site_, "museum") + ":"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace skin
