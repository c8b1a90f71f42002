// `skinrender render --board FILE` on files an attacker (or an accident) leaves at the path a
// kiosk reads: 200,000 '[', a symlink to /dev/zero, a FIFO, a file over the size cap, a
// directory. Each is refused with one line and exit code 2, at once and in little memory: the
// CLI runs as a child process and its peak RSS comes from wait4()'s rusage. Before the caps the
// first took 30 s and 7.6 GB, the second 30 s and 4.5 GB, and the FIFO hung.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "config/board_config.hpp"
#include "sanitizer.hpp"
#include "skinrender_child.hpp"

namespace fs = std::filesystem;

namespace skin {
namespace {

using test::ChildRun;
using test::runSkinrender;

int lineCount(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

class BoardFileCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skin-board-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // What any refusal costs: skinrender with an unknown option (its libraries, Mesa's included,
  // are about 55 MiB resident before main() runs), measured once.
  static const ChildRun& baseline() {
    static const ChildRun run = runSkinrender({"render", "--no-such-option"});
    return run;
  }

  // One hostile board: exit 2, one line naming the file and `reason`, within the bounds.
  void expectRefused(const std::string& board, const std::string& reason) {
    ASSERT_EQ(baseline().exit_code, 2) << baseline().output;
    const ChildRun r = runSkinrender(
        {"render", "--board", board, "--out", (dir_ / "out.png").string(), "--size", "16x16"});
    std::printf(
        "skinrender render --board %s: exit %d in %.3f s, peak RSS %.1f MiB (an unknown option: "
        "%.3f s, %.1f MiB)\n",
        board.c_str(), r.exit_code, r.wall_s, r.peak_rss_mib, baseline().wall_s,
        baseline().peak_rss_mib);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(lineCount(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(board), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out.png"));
    // Within 16 MiB and 1 s of what refusing an unknown option costs, and under the issue's
    // 256 MiB: measured here, the same 55 MiB and 0.3 s (with the machine's load at 16). See
    // sanitizer.hpp: ASan's shadow memory and quarantine are not the program's.
    if (!test::underAddressSanitizer()) {
      EXPECT_LT(r.peak_rss_mib, baseline().peak_rss_mib + 16.0);
      EXPECT_LT(r.peak_rss_mib, 256.0);
      EXPECT_LT(r.wall_s, baseline().wall_s + 1.0);
    }
  }

  fs::path dir_;
};

TEST_F(BoardFileCli, TwoHundredThousandOpenBracketsExitTwo) {
  std::ofstream((dir_ / "board.json").string()) << std::string(200000, '[');
  expectRefused((dir_ / "board.json").string(), "deeper than 32 levels");
}

TEST_F(BoardFileCli, SymlinkToDevZeroExitsTwo) {
  fs::create_symlink("/dev/zero", dir_ / "board.json");
  expectRefused((dir_ / "board.json").string(),
                "resolves to /dev/zero, a character device, not a regular file");
}

TEST_F(BoardFileCli, FifoExitsTwoWithoutWaitingForAWriter) {
  ASSERT_EQ(::mkfifo((dir_ / "board.json").c_str(), 0600), 0) << std::strerror(errno);
  expectRefused((dir_ / "board.json").string(), "a FIFO, not a regular file");
}

TEST_F(BoardFileCli, FileOverTheSizeCapExitsTwo) {
  std::ofstream((dir_ / "board.json").string()) << std::string(kMaxBoardFileBytes + 1, ' ');
  expectRefused((dir_ / "board.json").string(), "over the 1 MiB limit for a board file");
}

TEST_F(BoardFileCli, DirectoryExitsTwo) {
  fs::create_directories(dir_ / "board.json");
  expectRefused((dir_ / "board.json").string(), "a directory, not a regular file");
}

}  // namespace
}  // namespace skin
