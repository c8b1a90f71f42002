// `skinrender reference` as a user runs it: a PNG of the ground truth, an image compared with
// itself is exact, the --no-scatter and --diffuse-only modes are other images, and bad input
// is one line with exit code 2.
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

TEST(ReferenceCommand, NoScatterAndDiffuseOnlyAreOtherImages) {
  // Each mode is deterministic (an image compared with a second run of itself is exact) and
  // differs from the default: --no-scatter moves no light under the skin, --diffuse-only
  // drops the specular; the progress line names the mode.
  const std::string full = tempPath("full.png");
  ASSERT_EQ(runCli("reference " + kSmall + " --out " + full).exit_code, 0);
  for (const std::string mode : {"--no-scatter", "--diffuse-only", "--no-scatter --diffuse-only"}) {
    const std::string out = tempPath("mode.png");
    const CliRun run = runCli("reference " + kSmall + " " + mode + " --out " + out);
    ASSERT_EQ(run.exit_code, 0) << mode << "\n" << run.output;
    if (mode.find("--no-scatter") != std::string::npos) {
      EXPECT_NE(run.output.find("no scatter"), std::string::npos) << mode << "\n" << run.output;
    } else {
      EXPECT_NE(run.output.find("surface samples at 3 mm"), std::string::npos) << run.output;
    }
    EXPECT_EQ(run.output.find("diffuse only") != std::string::npos,
              mode.find("--diffuse-only") != std::string::npos)
        << mode << "\n"
        << run.output;
    const CliRun same = runCli("reference " + kSmall + " " + mode + " --out " +
                               tempPath("mode2.png") + " --compare " + out);
    ASSERT_EQ(same.exit_code, 0) << same.output;
    EXPECT_NE(same.output.find("PSNR inf dB"), std::string::npos) << mode << "\n" << same.output;
    const CliRun other = runCli("reference " + kSmall + " " + mode + " --out " +
                                tempPath("mode2.png") + " --compare " + full);
    ASSERT_EQ(other.exit_code, 0) << other.output;
    EXPECT_NE(other.output.find("PSNR"), std::string::npos) << mode << "\n" << other.output;
    EXPECT_EQ(other.output.find("PSNR inf dB"), std::string::npos) << mode << "\n" << other.output;
    std::filesystem::remove(out);
    std::filesystem::remove(tempPath("mode2.png"));
  }
  std::filesystem::remove(full);
}

TEST(ReferenceCommand, GpuVisibilityReadsTheGpusShadowMap) {
  // builtin:slab without scattering: with the GPU's shadow map the image is the ray-cast one
  // except along the shadow edge, where the map's PCF ramp softens it. Runs on the default
  // platform (EGL, else OSMesa).
  // 0.11 mm pixels: the 2048 shadow map's PCF ramp (0.11 mm on the slab) covers a pixel centre
  // in every row.
  const std::string args =
      "reference --scene builtin:slab --size 480x320 --spacing-mm 3 "
      "--no-cache --no-scatter --diffuse-only";
  const std::string raycast = tempPath("raycast.png");
  ASSERT_EQ(runCli(args + " --out " + raycast).exit_code, 0);
  const std::string gpu = tempPath("gpu.png");
  const CliRun run =
      runCli(args + " --visibility gpu --quality high --out " + gpu + " --compare " + raycast);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("the GPU's shadow map"), std::string::npos) << run.output;
  // Not the same image (the edge), but nearly: every row has one or two edge pixels of 480.
  EXPECT_EQ(run.output.find("PSNR inf dB"), std::string::npos) << run.output;
  const std::size_t at = run.output.find("PSNR ");
  ASSERT_NE(at, std::string::npos) << run.output;
  EXPECT_GT(std::stod(run.output.substr(at + 5)), 20.0) << run.output;
  const CliRun bad = runCli(args + " --visibility gpu --quality nope --out " + gpu);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_EQ(lines(bad.output), 1) << bad.output;
  EXPECT_NE(bad.output.find("--quality nope"), std::string::npos) << bad.output;
  std::filesystem::remove(raycast);
  std::filesystem::remove(gpu);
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
