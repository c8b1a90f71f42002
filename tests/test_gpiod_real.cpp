// The real libgpiod (skin_gpio as skinrender links it: 1.6, or 2.x in scripts/test_gpiod2.sh's
// tree) on a machine without GPIO chips, as on CI: one clear warning, the board's default
// preset, and the frame loop keeps trying the lines through the library, with back-off.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/board_catalog.hpp"
#include "control/quality_switch.hpp"
#include "setup/gpio_check.hpp"

namespace skin {
namespace {

bool machineHasGpioChips() {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
    if (entry.path().filename().string().rfind("gpiochip", 0) == 0) return true;
  }
  return false;
}

BoardConfig boardWithSwitch(const std::string& chip, const std::string& line_name) {
  BoardConfig b = resolveBoardConfig("rpi4");
  b.quality_switch.chip = chip;
  if (!line_name.empty()) {
    b.quality_switch.lines = {GpioLineRef{true, 0, line_name}};
    b.quality_switch.positions = {"medium", "high"};
  }
  return b;
}

class RealGpiod : public ::testing::Test {
 protected:
  void SetUp() override {
    if (machineHasGpioChips()) GTEST_SKIP() << "this machine has /dev/gpiochip*; test is for CI";
  }
};

TEST_F(RealGpiod, MissingChipIsOneWarningAndTheDefaultPreset) {
  const BoardConfig board = boardWithSwitch("gpiochip0", "");
  QualitySwitch sw(board, makeSystemLineSource(), monotonicNowNs());
  EXPECT_FALSE(sw.active());
  EXPECT_EQ(sw.currentPreset(), board.default_preset);
  const std::vector<std::string> warnings = sw.takeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
#if SKIN_GPIOD_API == 2
  EXPECT_EQ(
      warnings[0],
      "quality switch: cannot open GPIO chip 'gpiochip0' (gpiod_chip_open /dev/gpiochip0: "
      "ENOENT: No such file or directory): no such chip (gpiodetect lists the chips); "
      "staying on the board's default preset 'medium' and trying the lines again after 0.5 s, "
      "doubling to 8 s");
#elif defined(SKIN_HAVE_GPIOD)
  EXPECT_EQ(warnings[0],
            "quality switch: cannot open GPIO chip 'gpiochip0' (gpiod_chip_open_lookup: ENOENT: "
            "No such file or directory): no such chip (gpiodetect lists the chips); staying on "
            "the board's default preset 'medium' and trying the lines again after 0.5 s, doubling "
            "to 8 s");
#else
  EXPECT_NE(warnings[0].find("built without libgpiod"), std::string::npos) << warnings[0];
#endif
  EXPECT_EQ(warnings[0].find('\n'), std::string::npos);
}

// The switch keeps trying the real library while frames go on: every try below is a real
// open through libgpiod that fails on this machine, not a poll of a switch that gave up.
TEST_F(RealGpiod, RenderingContinuesWhileTheRealLibraryIsTriedWithBackoff) {
  const int64_t t0 = monotonicNowNs();
  QualitySwitch sw(boardWithSwitch("pinctrl-bcm2711", ""), makeSystemLineSource(), t0);
  ASSERT_EQ(sw.takeWarnings().size(), 1u);
  for (int frame = 1; frame <= 300; ++frame) {  // 4.8 s at 16 ms a frame
    EXPECT_FALSE(sw.pollPresetChange(t0 + frame * 16000000LL).has_value());
  }
  EXPECT_EQ(sw.currentPreset(), "medium");
  EXPECT_FALSE(sw.active());
  EXPECT_EQ(sw.faultCounts().outages, 1);
  EXPECT_EQ(sw.faultCounts().reopen_attempts, 3) << "at 0.5 s, 1.5 s and 3.5 s";
  EXPECT_EQ(sw.faultCounts().reopens, 0);
  EXPECT_TRUE(sw.faultCounts().lost_now);
  EXPECT_TRUE(sw.takeWarnings().empty()) << "the failed tries add no warnings";
  // The latest try's own error, from the library, is what describe() shows.
  const std::string described = sw.describe();
#if SKIN_GPIOD_API == 2
  EXPECT_NE(described.find(": lost (cannot open GPIO chip 'pinctrl-bcm2711' (no chip in /dev has "
                           "that label: ENOENT: No such file or directory)"),
            std::string::npos)
      << described;
#elif defined(SKIN_HAVE_GPIOD)
  EXPECT_NE(described.find(": lost (cannot open GPIO chip 'pinctrl-bcm2711' "
                           "(gpiod_chip_open_lookup: ENOENT: No such file or directory)"),
            std::string::npos)
      << described;
#else
  EXPECT_NE(described.find("built without libgpiod"), std::string::npos) << described;
#endif
}

TEST_F(RealGpiod, LineByNameOnNoChipSaysSo) {
  QualitySwitch sw(boardWithSwitch("", "QUALITY_SW"), makeSystemLineSource(), monotonicNowNs());
  const std::vector<std::string> warnings = sw.takeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
#if SKIN_GPIOD_API == 2
  EXPECT_EQ(
      warnings[0],
      "quality switch: no GPIO line named \"QUALITY_SW\" on any chip (no chip in /dev: "
      "ENOENT: No such file or directory); staying on the board's default preset 'medium' and "
      "trying the lines again after 0.5 s, doubling to 8 s");
#elif defined(SKIN_HAVE_GPIOD)
  EXPECT_EQ(
      warnings[0],
      "quality switch: no GPIO line named \"QUALITY_SW\" on any chip (gpiod_line_find: "
      "ENOENT: No such file or directory); staying on the board's default preset 'medium' and "
      "trying the lines again after 0.5 s, doubling to 8 s");
#endif
}

#if SKIN_GPIOD_API == 2
// 2.x opens chips by path and checks the path is a GPIO character device first.
TEST_F(RealGpiod, PathThatIsNotAChipSaysSo) {
  const std::string path = ::testing::TempDir() + "not_a_gpiochip";
  std::ofstream(path) << "plain file\n";
  QualitySwitch sw(boardWithSwitch(path, ""), makeSystemLineSource(), monotonicNowNs());
  const std::vector<std::string> warnings = sw.takeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "quality switch: cannot open GPIO chip '" + path + "' (gpiod_chip_open " +
                             path +
                             ": ENOTTY: Inappropriate ioctl for device): not a GPIO chip "
                             "(gpiodetect lists the chips); staying on the board's default "
                             "preset 'medium' and trying the lines again after 0.5 s, "
                             "doubling to 8 s");
}
#endif

TEST_F(RealGpiod, GpioCheckDescribesTheFault) {
  const std::string text = describeSwitchNow(boardWithSwitch("gpiochip0", ""));
  EXPECT_NE(text.find("board 'rpi4' (board_configs/rpi4.json (built in))"), std::string::npos)
      << text;
  EXPECT_NE(text.find("cannot read the switch: "), std::string::npos) << text;
  EXPECT_NE(text.find("skinrender would stay on the default preset 'medium'"), std::string::npos)
      << text;
}

TEST(RealGpiodAnyMachine, BackendNameSaysWhichLibraryRuns) {
  const std::string name = gpioBackendName();
#if SKIN_GPIOD_API == 2
  EXPECT_EQ(name.rfind("libgpiod 2.", 0), 0u) << name;
#elif SKIN_GPIOD_API == 1
  EXPECT_EQ(name.rfind("libgpiod 1.", 0), 0u) << name;
#else
  EXPECT_EQ(name, "none (built without libgpiod)");
#endif
}

TEST(RealGpiodAnyMachine, BoardWithoutSwitchOpensNothing) {
  const BoardConfig board = resolveBoardConfig("generic-mesa");
  QualitySwitch sw(board, makeSystemLineSource(), monotonicNowNs());
  EXPECT_FALSE(sw.active());
  EXPECT_TRUE(sw.takeWarnings().empty());
  EXPECT_EQ(sw.currentPreset(), "medium");
  EXPECT_NE(describeSwitchNow(board).find("no quality switch"), std::string::npos);
}

}  // namespace
}  // namespace skin
