// The libgpiod 1.6 backend (platform/gpio/gpiod_v1_backend.cpp, unchanged) linked against the
// fake in fakes/fake_gpiod.cpp: what it requests, how active-low and bias come out, how edge
// events reach the preset, and what each fault says.
#include <gtest/gtest.h>

#include <gpiod.h>

#include <cerrno>

#include "config/board_catalog.hpp"
#include "control/quality_switch.hpp"
#include "fake_gpiod.h"
#include "platform/gpio/gpiod_v1_backend.hpp"

namespace skin {
namespace {

constexpr int64_t kMs = 1000000;

BoardConfig rpi4() {
  return resolveBoardConfig("rpi4");
}  // pinctrl-bcm2711 line 17, pull-up

class GpiodBackend : public ::testing::Test {
 protected:
  void SetUp() override {
    fake_gpiod::reset();
    fake_gpiod::addChip("gpiochip0", "pinctrl-bcm2711", 58);
    fake_gpiod::setLineName("gpiochip0", 17, "GPIO17");
    fake_gpiod::setLineName("gpiochip0", 27, "GPIO27");
    // Event stamps near the real monotonic clock, as the kernel's are.
    t0_ = monotonicNowNs();
  }
  void TearDown() override {
    EXPECT_EQ(fake_gpiod::openChips(), 0) << "every chip handle is closed";
    EXPECT_EQ(fake_gpiod::requestedLines(), 0) << "every line is released";
    fake_gpiod::reset();
  }
  std::unique_ptr<QualitySwitch> open(const BoardConfig& b) {
    return std::make_unique<QualitySwitch>(b, makeGpiodV1LineSource(), t0_);
  }
  int64_t t0_ = 0;
};

TEST_F(GpiodBackend, RequestsBothEdgesAsSkinrenderWithActiveLowAndPullUp) {
  auto sw = open(rpi4());
  ASSERT_TRUE(sw->active()) << sw->takeWarnings().front();
  const fake_gpiod::Request r = fake_gpiod::lastRequest("gpiochip0", 17);
  EXPECT_TRUE(r.requested);
  EXPECT_EQ(r.consumer, "skinrender");
  EXPECT_EQ(r.request_type, GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES);
  EXPECT_EQ(r.flags, GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW | GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP);
}

TEST_F(GpiodBackend, EachBiasMapsToItsFlag) {
  const std::pair<GpioBias, int> cases[] = {
      {GpioBias::kAsIs, 0},
      {GpioBias::kDisabled, GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE},
      {GpioBias::kPullUp, GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP},
      {GpioBias::kPullDown, GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN}};
  for (const auto& [bias, flag] : cases) {
    BoardConfig b = rpi4();
    b.quality_switch.active_low = false;
    b.quality_switch.bias = bias;
    auto sw = open(b);
    EXPECT_EQ(fake_gpiod::lastRequest("gpiochip0", 17).flags, flag) << gpioBiasName(bias);
  }
}

TEST_F(GpiodBackend, OpenSwitchWithPullUpAndActiveLowReadsPositionZero) {
  fake_gpiod::setPhysical("gpiochip0", 17, -1);  // contact open: the pull-up holds it high
  auto sw = open(rpi4());
  EXPECT_EQ(sw->currentPreset(), "medium");  // positions[0]
}

TEST_F(GpiodBackend, ClosedSwitchToGroundIsActiveThroughActiveLow) {
  fake_gpiod::setPhysical("gpiochip0", 17, 0);
  auto sw = open(rpi4());
  EXPECT_EQ(sw->currentPreset(), "high");  // positions[1]
}

TEST_F(GpiodBackend, WithoutActiveLowTheSameLevelsSelectTheOtherPosition) {
  BoardConfig b = rpi4();
  b.quality_switch.active_low = false;
  fake_gpiod::setPhysical("gpiochip0", 17, 0);
  EXPECT_EQ(open(b)->currentPreset(), "medium");
}

TEST_F(GpiodBackend, BouncingEdgesThroughTheRealEventFd) {
  fake_gpiod::setPhysical("gpiochip0", 17, 1);
  auto sw = open(rpi4());
  ASSERT_EQ(sw->currentPreset(), "medium");
  // Closing the contact: physical 1 -> 0 with chatter. Active-low makes these logical rises.
  fake_gpiod::pushEdge("gpiochip0", 17, 0, t0_ + 100 * kMs);
  fake_gpiod::pushEdge("gpiochip0", 17, 1, t0_ + 101 * kMs);
  fake_gpiod::pushEdge("gpiochip0", 17, 0, t0_ + 104 * kMs);
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 110 * kMs).has_value());
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 133 * kMs).has_value());  // 29 ms < 30 ms debounce
  EXPECT_EQ(sw->pollPresetChange(t0_ + 134 * kMs), std::optional<std::string>("high"));
  // Opening it again, cleanly.
  fake_gpiod::pushEdge("gpiochip0", 17, 1, t0_ + 500 * kMs);
  EXPECT_EQ(sw->pollPresetChange(t0_ + 540 * kMs), std::optional<std::string>("medium"));
}

TEST_F(GpiodBackend, ShortGlitchIsFilteredEvenWhenPolledLate) {
  fake_gpiod::setPhysical("gpiochip0", 17, 1);
  auto sw = open(rpi4());
  fake_gpiod::pushEdge("gpiochip0", 17, 0, t0_ + 100 * kMs);
  fake_gpiod::pushEdge("gpiochip0", 17, 1, t0_ + 102 * kMs);
  // A slow frame reads both edges at once, long after: the level went back, nothing changes.
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 300 * kMs).has_value());
  EXPECT_EQ(sw->currentPreset(), "medium");
}

TEST_F(GpiodBackend, ManyQueuedEventsAreDrainedInOneFrame) {
  fake_gpiod::setPhysical("gpiochip0", 17, 1);
  auto sw = open(rpi4());
  int level = 1;
  for (int i = 0; i < 41; ++i) {  // more than the backend's 16-event read buffer
    level ^= 1;
    fake_gpiod::pushEdge("gpiochip0", 17, level, t0_ + (100 + i) * kMs);
  }
  ASSERT_EQ(level, 0);
  EXPECT_EQ(sw->pollPresetChange(t0_ + 200 * kMs), std::optional<std::string>("high"));
}

TEST_F(GpiodBackend, TwoLineSelectorMapsLinesToBits) {
  BoardConfig b = resolveBoardConfig("rk3588");  // gpio3 lines 4 (bit 0) and 5 (bit 1)
  fake_gpiod::addChip("gpiochip3", "gpio3", 32);
  fake_gpiod::setPhysical("gpiochip3", 4, 1);  // active-low: logical 0
  fake_gpiod::setPhysical("gpiochip3", 5, 0);  // logical 1
  auto sw = open(b);
  ASSERT_TRUE(sw->active());
  EXPECT_EQ(sw->currentPreset(), "high");                    // position 0b10
  fake_gpiod::pushEdge("gpiochip3", 4, 0, t0_ + 100 * kMs);  // -> 0b11
  EXPECT_EQ(sw->pollPresetChange(t0_ + 130 * kMs), std::optional<std::string>("ultra"));
}

TEST_F(GpiodBackend, ChipByPathNumberAndLabel) {
  for (const char* chip : {"/dev/gpiochip0", "gpiochip0", "0", "pinctrl-bcm2711"}) {
    BoardConfig b = rpi4();
    b.quality_switch.chip = chip;
    EXPECT_TRUE(open(b)->active()) << chip;
  }
}

TEST_F(GpiodBackend, LineByNameOnAChipAndOnAnyChip) {
  BoardConfig b = rpi4();
  b.quality_switch.lines = {GpioLineRef{true, 0, "GPIO27"}};
  fake_gpiod::setPhysical("gpiochip0", 27, 0);
  {
    auto sw = open(b);
    EXPECT_TRUE(fake_gpiod::lastRequest("gpiochip0", 27).requested);
    EXPECT_EQ(sw->currentPreset(), "high");
  }
  b.quality_switch.chip.clear();  // as `gpiofind GPIO27` resolves it
  auto sw = open(b);
  EXPECT_TRUE(sw->active());
  EXPECT_EQ(sw->currentPreset(), "high");
}

TEST_F(GpiodBackend, ChipMissing) {
  BoardConfig b = rpi4();
  b.quality_switch.chip = "gpiochip7";
  auto sw = open(b);
  EXPECT_FALSE(sw->active());
  EXPECT_EQ(sw->currentPreset(), "medium");
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{
                "quality switch: cannot open GPIO chip 'gpiochip7' (gpiod_chip_open_lookup: "
                "ENOENT: No such file or directory): no such chip (gpiodetect lists the chips); "
                "staying on the board's default preset 'medium' and trying the lines again after "
                "0.5 s, doubling to 8 s"}));
}

TEST_F(GpiodBackend, PermissionDenied) {
  fake_gpiod::failOpen("pinctrl-bcm2711", EACCES);
  auto sw = open(rpi4());
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{
                "quality switch: cannot open GPIO chip 'pinctrl-bcm2711' "
                "(gpiod_chip_open_lookup: EACCES: Permission denied): permission denied; add the "
                "user to the group owning /dev/gpiochip* (often 'gpio') or install a udev rule; "
                "staying on the board's default preset 'medium' and trying the lines again after "
                "0.5 s, doubling to 8 s"}));
}

TEST_F(GpiodBackend, LineBusyNamesTheOtherConsumer) {
  fake_gpiod::failRequest("gpiochip0", 17, EBUSY, "gpio-keys");
  auto sw = open(rpi4());
  EXPECT_FALSE(sw->active());
  EXPECT_EQ(
      sw->takeWarnings(),
      (std::vector<std::string>{
          "quality switch: gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\": cannot request "
          "the line (gpiod_line_request: EBUSY: Device or resource busy): line busy, "
          "already requested by 'gpio-keys' (gpioinfo shows it); staying on the board's "
          "default preset 'medium' and trying the lines again after 0.5 s, doubling to 8 s"}));
}

TEST_F(GpiodBackend, SecondLineFailingReleasesTheFirst) {
  BoardConfig b = resolveBoardConfig("rk3588");
  fake_gpiod::addChip("gpiochip3", "gpio3", 32);
  fake_gpiod::failRequest("gpiochip3", 5, EBUSY);
  auto sw = open(b);
  EXPECT_FALSE(sw->active());
  EXPECT_EQ(fake_gpiod::requestedLines(), 0);
  EXPECT_EQ(fake_gpiod::openChips(), 0);
}

TEST_F(GpiodBackend, OffsetBeyondTheChip) {
  BoardConfig b = rpi4();
  b.quality_switch.lines = {GpioLineRef{false, 99, ""}};
  auto sw = open(b);
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{
                "quality switch: chip 'pinctrl-bcm2711' has no line 99 (it has 58 lines; "
                "gpiod_chip_get_line: EINVAL: Invalid argument); staying on the board's default "
                "preset 'medium' and trying the lines again after 0.5 s, doubling to 8 s"}));
}

TEST_F(GpiodBackend, OldKernelRejectingBiasSaysSo) {
  fake_gpiod::failRequest("gpiochip0", 17, EINVAL);
  auto sw = open(rpi4());
  const std::string w = sw->takeWarnings().at(0);
  EXPECT_NE(w.find("bias needs Linux 5.5 or later, try \"bias\": \"as-is\""), std::string::npos)
      << w;
}

TEST_F(GpiodBackend, ChipRemovedWhileRunningKeepsThePresetAndIsReopenedWithBackoff) {
  fake_gpiod::setPhysical("gpiochip0", 17, 0);
  auto sw = open(rpi4());
  ASSERT_EQ(sw->currentPreset(), "high");
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 16 * kMs).has_value());
  fake_gpiod::removeChip("gpiochip0");
  const int64_t lost = t0_ + 32 * kMs;
  EXPECT_FALSE(sw->pollPresetChange(lost).has_value());
  EXPECT_FALSE(sw->active());
  EXPECT_EQ(sw->currentPreset(), "high");
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{
                "quality switch: gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\": the GPIO chip "
                "went away (event fd reports POLLHUP; chip removed while running?); keeping "
                "preset 'high' and trying the lines again after 0.5 s, doubling to 8 s"}));
  EXPECT_EQ(fake_gpiod::requestedLines(), 0) << "released at the fault, not at exit";
  EXPECT_EQ(fake_gpiod::openChips(), 0);
  EXPECT_EQ(sw->faultCounts().outages, 1);
  EXPECT_TRUE(sw->faultCounts().lost_now);

  // Frames go on; nothing is tried before 0.5 s, then after 1 s and 2 s more.
  for (int64_t t = lost + 16 * kMs; t < lost + 500 * kMs; t += 16 * kMs) {
    EXPECT_FALSE(sw->pollPresetChange(t).has_value());
  }
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 0);
  EXPECT_FALSE(sw->pollPresetChange(lost + 500 * kMs).has_value());
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 1);
  EXPECT_FALSE(sw->pollPresetChange(lost + 1499 * kMs).has_value());
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 1);
  EXPECT_FALSE(sw->pollPresetChange(lost + 1500 * kMs).has_value());
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 2);
  EXPECT_EQ(fake_gpiod::openChips(), 0) << "a failed try holds nothing";
  EXPECT_TRUE(sw->takeWarnings().empty()) << "one warning per outage, not per try";

  // The chip comes back, its switch moved meanwhile (contact open: position 0).
  fake_gpiod::restoreChip("gpiochip0");
  fake_gpiod::setPhysical("gpiochip0", 17, 1);
  EXPECT_FALSE(sw->pollPresetChange(lost + 3499 * kMs).has_value());
  EXPECT_EQ(sw->pollPresetChange(lost + 3500 * kMs), std::optional<std::string>("medium"));
  EXPECT_TRUE(sw->active());
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 3);
  EXPECT_EQ(sw->faultCounts().reopens, 1);
  EXPECT_FALSE(sw->faultCounts().lost_now);
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{"quality switch: lines re-opened after 3 tries (outage 1); "
                                      "reads 0, preset 'medium'"}));
  EXPECT_EQ(fake_gpiod::requestedLines(), 1);

  // Edges arrive through the new request.
  fake_gpiod::pushEdge("gpiochip0", 17, 0, lost + 3600 * kMs);
  EXPECT_EQ(sw->pollPresetChange(lost + 3631 * kMs), std::optional<std::string>("high"));
}

TEST_F(GpiodBackend, EachWayTheChipGoesIsOneOutageNamedByItsCause) {
  const std::string line = "gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\": ";
  const std::pair<fake_gpiod::Removal, std::string> cases[] = {
      {fake_gpiod::Removal::kHangUp,
       "the GPIO chip went away (event fd reports POLLHUP; chip removed while running?)"},
      {fake_gpiod::Removal::kPollError,
       "the GPIO chip went away (event fd reports POLLERR; chip removed while running?)"},
      {fake_gpiod::Removal::kFdClosed,
       "the GPIO chip went away (event fd reports POLLNVAL; chip removed while running?)"},
      {fake_gpiod::Removal::kReadFails,
       "cannot read events (gpiod_line_event_read_fd_multiple: ENODEV: No such device; chip "
       "removed while running)"}};
  for (const auto& [how, says] : cases) {
    SCOPED_TRACE(says);
    auto sw = open(rpi4());
    fake_gpiod::removeChip("gpiochip0", how);
    EXPECT_FALSE(sw->pollPresetChange(t0_ + 16 * kMs).has_value());
    const std::vector<std::string> warnings = sw->takeWarnings();
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "quality switch: " + line + says +
                               "; keeping preset 'medium' and trying the lines again after "
                               "0.5 s, doubling to 8 s");
    EXPECT_EQ(fake_gpiod::requestedLines(), 0);
    fake_gpiod::restoreChip("gpiochip0");
    EXPECT_FALSE(sw->pollPresetChange(t0_ + 516 * kMs).has_value());
    EXPECT_TRUE(sw->active());
    EXPECT_EQ(sw->faultCounts().outages, 1);
    EXPECT_EQ(sw->faultCounts().reopens, 1);
  }
}

TEST_F(GpiodBackend, FailedFirstLevelReadIsAnOutageEndedByTheNextGoodRead) {
  fake_gpiod::setPhysical("gpiochip0", 17, 0);
  fake_gpiod::failValueRead("gpiochip0", 17, EIO);
  auto sw = open(rpi4());
  EXPECT_FALSE(sw->active());
  EXPECT_EQ(sw->currentPreset(), "medium");
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{
                "quality switch: gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\": cannot read the "
                "value (gpiod_line_get_value: EIO: Input/output error); staying on the board's "
                "default preset 'medium' and trying the lines again after 0.5 s, doubling to "
                "8 s"}));
  EXPECT_EQ(fake_gpiod::requestedLines(), 0) << "the request is not kept half-open";
  fake_gpiod::failValueRead("gpiochip0", 17, 0);
  EXPECT_EQ(sw->pollPresetChange(t0_ + 500 * kMs), std::optional<std::string>("high"));
  EXPECT_EQ(sw->faultCounts().outages, 1);
  EXPECT_EQ(sw->faultCounts().reopens, 1);
}

TEST_F(GpiodBackend, RequestFailingOnReopenBacksOffTo8sWithoutMoreWarnings) {
  auto sw = open(rpi4());
  fake_gpiod::removeChip("gpiochip0");
  EXPECT_FALSE(sw->pollPresetChange(t0_).has_value());
  ASSERT_EQ(sw->takeWarnings().size(), 1u);
  fake_gpiod::restoreChip("gpiochip0");
  fake_gpiod::failRequest("gpiochip0", 17, EBUSY, "gpio-keys");
  // Tries at 0.5, 1.5, 3.5, 7.5, 15.5 and 23.5 s: the wait doubles, then stays at 8 s.
  for (int64_t t = t0_; t <= t0_ + 24000 * kMs; t += 16 * kMs) {
    EXPECT_FALSE(sw->pollPresetChange(t).has_value());
  }
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 6);
  EXPECT_TRUE(sw->takeWarnings().empty());
  EXPECT_EQ(fake_gpiod::requestedLines(), 0);
  EXPECT_EQ(fake_gpiod::openChips(), 0);
  fake_gpiod::failRequest("gpiochip0", 17, 0);
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 32000 * kMs).has_value());
  EXPECT_TRUE(sw->active());
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 7);
  EXPECT_EQ(sw->faultCounts().reopens, 1);
}

TEST_F(GpiodBackend, GpioCheckReadsTheLinesNow) {
  fake_gpiod::setPhysical("gpiochip0", 17, 0);
  const std::string text = describeSwitchNow(rpi4(), makeGpiodV1LineSource());
  EXPECT_EQ(text,
            "board 'rpi4' (board_configs/rpi4.json (built in))\n"
            "wiring: chip 'pinctrl-bcm2711', line 17 (bit 0), active-low, bias pull-up, debounce "
            "30 ms\n"
            "bit 0: gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\" reads 1 (logical: the "
            "physical level is inverted, active-low)\n"
            "position 1 (1) selects preset 'high'\n");
}

}  // namespace
}  // namespace skin
