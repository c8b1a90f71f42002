// `skinrender reference` as a user runs it: a PNG of the ground truth, an image compared with
// itself is exact, and bad input is one line with exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>

namespace skin {
namespace {

struct CliRun {
  int exit_code;
  std::string output;
};

CliRun runCli(const std::string& args) {
  const std::string command = std::string(SKINRENDER_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer{};
  while (pipe && fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("skin_refcmd_" + std::to_string(getpid()) + "_" + name))
      .string();
}

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// Small and coarse, so the whole reference takes well under a second.
const std::string kSmall = "--size 64x40 --spacing-mm 3 --no-cache";

TEST(ReferenceCommand, WritesThePngAndAnImageMatchesItself) {
  const std::string out = tempPath("ref.png");
  const CliRun run = runCli("reference " + kSmall + " --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_TRUE(std::filesystem::exists(out));
  const CliRun same =
      runCli("reference " + kSmall + " --out " + tempPath("ref2.png") + " --compare " + out);
  ASSERT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find("PSNR inf dB"), std::string::npos) << same.output;
  EXPECT_NE(same.output.find("RMSE 0.000"), std::string::npos) << same.output;
  std::filesystem::remove(out);
  std::filesystem::remove(tempPath("ref2.png"));
}

TEST(ReferenceCommand, BadInputIsOneLineAndExitCode2) {
  const std::string out = tempPath("ref3.png");
  ASSERT_EQ(runCli("reference " + kSmall + " --out " + out).exit_code, 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"reference --size 0x40", "--size"},
      {"reference --spacing-mm 0", "--spacing-mm"},
      {"reference " + kSmall + " --compare /nonexistent/a.png", "--compare"},
      {"reference --size 65x40 --no-cache --compare " + out, "differs from --size"},
      {"reference " + kSmall + " --scene /nonexistent/head.glb", "head.glb"},
      {"reference " + kSmall + " --out /nonexistent/dir/ref.png", "--out"},
  };
  for (const auto& [args, needle] : cases) {
    const CliRun run = runCli(args);
    EXPECT_EQ(run.exit_code, 2) << args << "\n" << run.output;
    EXPECT_EQ(lines(run.output), 1) << args << "\n" << run.output;
    EXPECT_NE(run.output.find(needle), std::string::npos) << args << "\n" << run.output;
  }
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace skin
