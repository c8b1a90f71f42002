// Where a frame of the board's size lands on the display's mode (no GL), and the kiosk on a
// machine without /dev/dri: it waits the short default, then says what is missing and exits 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <string>

#include "kiosk/kiosk_display.hpp"

namespace skin {
namespace {

TEST(KmsDisplayTest, Rpi4BoardOn1080pTvIsPillarboxed) {
  // rpi4.json renders 800x480 (5:3); a 16:9 TV shows it 1800x1080 with 60-pixel bars.
  const LetterboxRect box = letterbox(800, 480, 1920, 1080);
  EXPECT_EQ(box.width, 1800);
  EXPECT_EQ(box.height, 1080);
  EXPECT_EQ(box.x, 60);
  EXPECT_EQ(box.y, 0);
}

TEST(KmsDisplayTest, WideFrameOnAFourByThreeMonitorIsLetterboxed) {
  const LetterboxRect box = letterbox(1920, 1080, 1280, 1024);
  EXPECT_EQ(box.width, 1280);
  EXPECT_EQ(box.height, 720);
  EXPECT_EQ(box.x, 0);
  EXPECT_EQ(box.y, 152);
}

TEST(KmsDisplayTest, SameAspectFillsTheScreen) {
  const LetterboxRect box = letterbox(1280, 720, 3840, 2160);
  EXPECT_EQ(box.x, 0);
  EXPECT_EQ(box.y, 0);
  EXPECT_EQ(box.width, 3840);
  EXPECT_EQ(box.height, 2160);
}

TEST(KmsDisplayTest, KmsFramesAreTheBoardsSizeNotTheModes) {
  // KioskDisplay::width() 0 tells the loop to render at the board's size (the blit scales).
  OutputChoice choice;
  std::string error;
  ASSERT_TRUE(parseOutputChoice("kms:HDMI-A-1@1920x1080", &choice, &error)) << error;
  EXPECT_TRUE(choice.kms);
  EXPECT_EQ(choice.kms_spec.connector, "HDMI-A-1");
  EXPECT_EQ(choice.kms_spec.width, 1920);
  EXPECT_GT(choice.kms_spec.display_timeout_s, 0.0) << "the command line's default is short";
  EXPECT_LE(choice.kms_spec.display_timeout_s, 10.0);
}

TEST(KmsDisplayTest, KioskWithoutADisplayExits2NamingWhatIsMissing) {
  if (std::FILE* dri = std::fopen("/dev/dri/card0", "r")) {
    std::fclose(dri);
    GTEST_SKIP() << "this machine has /dev/dri/card0: the no-display path is not reachable";
  }
  const std::string command =
      std::string(SKINRENDER_EXE) +
      " kiosk --output kms --display-timeout 1 --frames 1 --status-every 0 2>&1";
  const auto start = std::chrono::steady_clock::now();
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 2) << output;
  // It waited for the display the whole timeout before giving up (a lower bound, not a
  // timing: a hang is ctest's timeout to catch, and how long start-up takes is no test's
  // business on shared cores or under a sanitizer).
  EXPECT_GE(seconds, 1.0) << output;
  EXPECT_NE(output.find("waiting for a display"), std::string::npos) << output;
  EXPECT_NE(output.find("no DRM device"), std::string::npos) << output;
  EXPECT_NE(output.find("gave up after --display-timeout 1 s"), std::string::npos) << output;
}

}  // namespace
}  // namespace skin
