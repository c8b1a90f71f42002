// The real libgpiod (skin_gpio as skinrender links it: 1.6, or 2.x in scripts/test_gpiod2.sh's
// tree) on a machine without GPIO chips, as on CI: one clear warning, the board's default
// preset, and the frame loop keeps polling safely.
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
  EXPECT_EQ(warnings[0],
            "quality switch: cannot open GPIO chip 'gpiochip0' (gpiod_chip_open /dev/gpiochip0: "
            "ENOENT: No such file or directory): no such chip (gpiodetect lists the chips); "
            "staying on the board's default preset 'medium'");
#elif defined(SKIN_HAVE_GPIOD)
  EXPECT_EQ(warnings[0],
            "quality switch: cannot open GPIO chip 'gpiochip0' (gpiod_chip_open_lookup: ENOENT: "
            "No such file or directory): no such chip (gpiodetect lists the chips); staying on "
            "the board's default preset 'medium'");
#else
  EXPECT_NE(warnings[0].find("built without libgpiod"), std::string::npos) << warnings[0];
#endif
  EXPECT_EQ(warnings[0].find('\n'), std::string::npos);
}

TEST_F(RealGpiod, RenderingContinuesAfterTheFault) {
  QualitySwitch sw(boardWithSwitch("pinctrl-bcm2711", ""), makeSystemLineSource(),
                   monotonicNowNs());
  for (int frame = 0; frame < 300; ++frame) {
    EXPECT_FALSE(sw.pollPresetChange(monotonicNowNs() + frame * 16000000LL).has_value());
  }
  EXPECT_EQ(sw.currentPreset(), "medium");
  EXPECT_EQ(sw.takeWarnings().size(), 1u) << "the fault is reported once, not every frame";
  EXPECT_TRUE(sw.takeWarnings().empty());
}

TEST_F(RealGpiod, LineByNameOnNoChipSaysSo) {
  QualitySwitch sw(boardWithSwitch("", "QUALITY_SW"), makeSystemLineSource(), monotonicNowNs());
  const std::vector<std::string> warnings = sw.takeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
#if SKIN_GPIOD_API == 2
  EXPECT_EQ(warnings[0],
            "quality switch: no GPIO line named \"QUALITY_SW\" on any chip (no chip in /dev: "
            "ENOENT: No such file or directory); staying on the board's default preset 'medium'");
#elif defined(SKIN_HAVE_GPIOD)
  EXPECT_EQ(warnings[0],
            "quality switch: no GPIO line named \"QUALITY_SW\" on any chip (gpiod_line_find: "
            "ENOENT: No such file or directory); staying on the board's default preset 'medium'");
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
                             "preset 'medium'");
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
