// The libgpiod 2.x backend (platform/gpio/gpiod_v2_backend.cpp, unchanged) linked against the
// fake in fakes/fake_gpiod_v2.cpp: the same properties as the 1.6 backend's tests
// (test_gpiod_backend.cpp) through 2.x's line settings, requests and edge-event buffers, plus
// what 2.x leaves to us: finding chips by number or label and lines by name, and freeing
// every object it hands out.
#include <gtest/gtest.h>

#include <gpiod.h>

#include <cerrno>

#include "config/board_catalog.hpp"
#include "control/quality_switch.hpp"
#include "fake_gpiod_v2.h"
#include "platform/gpio/gpiod_v2_backend.hpp"

namespace skin {
namespace {

constexpr int64_t kMs = 1000000;

BoardConfig rpi4() {
  return resolveBoardConfig("rpi4");
}  // pinctrl-bcm2711 line 17, pull-up

class GpiodV2Backend : public ::testing::Test {
 protected:
  void SetUp() override {
    fake_gpiod_v2::reset();
    fake_gpiod_v2::addChip("gpiochip0", "pinctrl-bcm2711", 58);
    fake_gpiod_v2::setLineName("gpiochip0", 17, "GPIO17");
    fake_gpiod_v2::setLineName("gpiochip0", 27, "GPIO27");
    // Event stamps near the real monotonic clock, as the kernel's are.
    t0_ = monotonicNowNs();
  }
  void TearDown() override {
    EXPECT_EQ(fake_gpiod_v2::openChips(), 0) << "every chip handle is closed";
    EXPECT_EQ(fake_gpiod_v2::liveRequests(), 0) << "every line request is released";
    EXPECT_EQ(fake_gpiod_v2::liveObjects(), 0) << "every info, settings, config, buffer is freed";
    EXPECT_EQ(fake_gpiod_v2::readsThatWouldBlock(), 0) << "no read waited for an event";
    fake_gpiod_v2::reset();
  }
  static std::unique_ptr<GpioLineSource> source() {
    return makeGpiodV2LineSource(fake_gpiod_v2::devDir());
  }
  std::unique_ptr<QualitySwitch> open(const BoardConfig& b) {
    return std::make_unique<QualitySwitch>(b, source(), t0_);
  }
  int64_t t0_ = 0;
};

TEST_F(GpiodV2Backend, RequestsAnInputWithBothEdgesAsSkinrenderWithActiveLowAndPullUp) {
  auto sw = open(rpi4());
  ASSERT_TRUE(sw->active()) << sw->takeWarnings().front();
  const fake_gpiod_v2::Request r = fake_gpiod_v2::lastRequest("gpiochip0", 17);
  EXPECT_TRUE(r.requested);
  EXPECT_EQ(r.consumer, "skinrender");
  EXPECT_EQ(r.direction, GPIOD_LINE_DIRECTION_INPUT);
  EXPECT_EQ(r.edge_detection, GPIOD_LINE_EDGE_BOTH);
  EXPECT_TRUE(r.active_low);
  EXPECT_EQ(r.bias, GPIOD_LINE_BIAS_PULL_UP);
  EXPECT_EQ(r.event_clock, GPIOD_LINE_CLOCK_MONOTONIC) << "the debouncer compares with monotonic";
  EXPECT_EQ(r.offsets, std::vector<unsigned>{17});
}

TEST_F(GpiodV2Backend, EachBiasMapsToItsSetting) {
  const std::pair<GpioBias, int> cases[] = {{GpioBias::kAsIs, GPIOD_LINE_BIAS_AS_IS},
                                            {GpioBias::kDisabled, GPIOD_LINE_BIAS_DISABLED},
                                            {GpioBias::kPullUp, GPIOD_LINE_BIAS_PULL_UP},
                                            {GpioBias::kPullDown, GPIOD_LINE_BIAS_PULL_DOWN}};
  for (const auto& [bias, setting] : cases) {
    BoardConfig b = rpi4();
    b.quality_switch.active_low = false;
    b.quality_switch.bias = bias;
    auto sw = open(b);
    const fake_gpiod_v2::Request r = fake_gpiod_v2::lastRequest("gpiochip0", 17);
    EXPECT_EQ(r.bias, setting) << gpioBiasName(bias);
    EXPECT_FALSE(r.active_low) << gpioBiasName(bias);
  }
}

TEST_F(GpiodV2Backend, OpenSwitchWithPullUpAndActiveLowReadsPositionZero) {
  fake_gpiod_v2::setPhysical("gpiochip0", 17, -1);  // contact open: the pull-up holds it high
  auto sw = open(rpi4());
  EXPECT_EQ(sw->currentPreset(), "medium");  // positions[0]
}

TEST_F(GpiodV2Backend, ClosedSwitchToGroundIsActiveThroughActiveLow) {
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 0);
  auto sw = open(rpi4());
  EXPECT_EQ(sw->currentPreset(), "high");  // positions[1]
}

TEST_F(GpiodV2Backend, WithoutActiveLowTheSameLevelsSelectTheOtherPosition) {
  BoardConfig b = rpi4();
  b.quality_switch.active_low = false;
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 0);
  EXPECT_EQ(open(b)->currentPreset(), "medium");
}

TEST_F(GpiodV2Backend, BouncingEdgesThroughTheRequestFd) {
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 1);
  auto sw = open(rpi4());
  ASSERT_EQ(sw->currentPreset(), "medium");
  // Closing the contact: physical 1 -> 0 with chatter. Active-low makes these logical rises.
  fake_gpiod_v2::pushEdge("gpiochip0", 17, 0, t0_ + 100 * kMs);
  fake_gpiod_v2::pushEdge("gpiochip0", 17, 1, t0_ + 101 * kMs);
  fake_gpiod_v2::pushEdge("gpiochip0", 17, 0, t0_ + 104 * kMs);
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 110 * kMs).has_value());
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 133 * kMs).has_value());  // 29 ms < 30 ms debounce
  EXPECT_EQ(sw->pollPresetChange(t0_ + 134 * kMs), std::optional<std::string>("high"));
  // Opening it again, cleanly.
  fake_gpiod_v2::pushEdge("gpiochip0", 17, 1, t0_ + 500 * kMs);
  EXPECT_EQ(sw->pollPresetChange(t0_ + 540 * kMs), std::optional<std::string>("medium"));
}

TEST_F(GpiodV2Backend, EventsComeOutLogicalAndOnTheKernelsTimestamps) {
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 1);
  BoardConfig b = rpi4();
  GpioLineRequest request = lineRequestFor(b.quality_switch);
  auto lines = source();
  std::string error;
  ASSERT_TRUE(lines->open(request, &error)) << error;
  std::vector<EdgeEvent> events;
  ASSERT_TRUE(lines->readEvents(&events, &error)) << error;
  EXPECT_TRUE(events.empty()) << "nothing queued, and the read did not wait";
  fake_gpiod_v2::pushEdge("gpiochip0", 17, 0, t0_ + 7 * kMs);  // physical fall, active-low
  fake_gpiod_v2::pushEdge("gpiochip0", 17, 1, t0_ + 9 * kMs);
  ASSERT_TRUE(lines->readEvents(&events, &error)) << error;
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].bit, 0u);
  EXPECT_TRUE(events[0].rising);
  EXPECT_EQ(events[0].timestamp_ns, t0_ + 7 * kMs);
  EXPECT_FALSE(events[1].rising);
  EXPECT_EQ(events[1].timestamp_ns, t0_ + 9 * kMs);
  unsigned levels = 99;
  ASSERT_TRUE(lines->readLevels(&levels, &error)) << error;
  EXPECT_EQ(levels, 0u) << "physical 1 through active-low";
}

TEST_F(GpiodV2Backend, ShortGlitchIsFilteredEvenWhenPolledLate) {
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 1);
  auto sw = open(rpi4());
  fake_gpiod_v2::pushEdge("gpiochip0", 17, 0, t0_ + 100 * kMs);
  fake_gpiod_v2::pushEdge("gpiochip0", 17, 1, t0_ + 102 * kMs);
  // A slow frame reads both edges at once, long after: the level went back, nothing changes.
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 300 * kMs).has_value());
  EXPECT_EQ(sw->currentPreset(), "medium");
}

TEST_F(GpiodV2Backend, ManyQueuedEventsAreDrainedInOneFrame) {
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 1);
  auto sw = open(rpi4());
  int level = 1;
  for (int i = 0; i < 41; ++i) {  // more than the backend's 16-event buffer
    level ^= 1;
    fake_gpiod_v2::pushEdge("gpiochip0", 17, level, t0_ + (100 + i) * kMs);
  }
  ASSERT_EQ(level, 0);
  EXPECT_EQ(sw->pollPresetChange(t0_ + 200 * kMs), std::optional<std::string>("high"));
}

TEST_F(GpiodV2Backend, TwoLineSelectorMapsLinesToBits) {
  BoardConfig b = resolveBoardConfig("rk3588");  // gpio3 lines 4 (bit 0) and 5 (bit 1)
  fake_gpiod_v2::addChip("gpiochip3", "gpio3", 32);
  fake_gpiod_v2::setPhysical("gpiochip3", 4, 1);  // active-low: logical 0
  fake_gpiod_v2::setPhysical("gpiochip3", 5, 0);  // logical 1
  auto sw = open(b);
  ASSERT_TRUE(sw->active());
  EXPECT_EQ(sw->currentPreset(), "high");                       // position 0b10
  fake_gpiod_v2::pushEdge("gpiochip3", 4, 0, t0_ + 100 * kMs);  // -> 0b11
  EXPECT_EQ(sw->pollPresetChange(t0_ + 130 * kMs), std::optional<std::string>("ultra"));
}

TEST_F(GpiodV2Backend, ChipByPathNameNumberAndLabel) {
  // Chips numbered past 9 as well, so a scan in name order would find gpiochip10 first.
  fake_gpiod_v2::addChip("gpiochip10", "gpio-expander", 16);
  for (const std::string& chip : {fake_gpiod_v2::devDir() + "/gpiochip0", std::string("gpiochip0"),
                                  std::string("0"), std::string("pinctrl-bcm2711")}) {
    BoardConfig b = rpi4();
    b.quality_switch.chip = chip;
    auto sw = open(b);
    EXPECT_TRUE(sw->active()) << chip;
    EXPECT_TRUE(fake_gpiod_v2::lastRequest("gpiochip0", 17).requested) << chip;
  }
  BoardConfig b = rpi4();
  b.quality_switch.chip = "gpio-expander";
  b.quality_switch.lines = {GpioLineRef{false, 3, ""}};
  auto sw = open(b);
  EXPECT_TRUE(fake_gpiod_v2::lastRequest("gpiochip10", 3).requested);
}

TEST_F(GpiodV2Backend, LineByNameOnAChipAndOnAnyChip) {
  fake_gpiod_v2::addChip("gpiochip1", "other", 8);  // the same name again: the first chip wins
  fake_gpiod_v2::setLineName("gpiochip1", 2, "GPIO27");
  BoardConfig b = rpi4();
  b.quality_switch.lines = {GpioLineRef{true, 0, "GPIO27"}};
  fake_gpiod_v2::setPhysical("gpiochip0", 27, 0);
  {
    auto sw = open(b);
    EXPECT_TRUE(fake_gpiod_v2::lastRequest("gpiochip0", 27).requested);
    EXPECT_EQ(sw->currentPreset(), "high");
  }
  b.quality_switch.chip.clear();  // as `gpiofind GPIO27` resolves it: the first chip with it
  auto sw = open(b);
  EXPECT_TRUE(sw->active());
  EXPECT_TRUE(fake_gpiod_v2::lastRequest("gpiochip0", 27).requested);
  EXPECT_FALSE(fake_gpiod_v2::lastRequest("gpiochip1", 2).requested);
  EXPECT_EQ(sw->currentPreset(), "high");
}

TEST_F(GpiodV2Backend, LineByNameOnASecondChip) {
  fake_gpiod_v2::addChip("gpiochip1", "gpio-expander", 8);
  fake_gpiod_v2::setLineName("gpiochip1", 5, "QUALITY_SW");
  BoardConfig b = rpi4();
  b.quality_switch.chip.clear();
  b.quality_switch.lines = {GpioLineRef{true, 0, "QUALITY_SW"}};
  auto lines = source();
  std::string error;
  ASSERT_TRUE(lines->open(lineRequestFor(b.quality_switch), &error)) << error;
  EXPECT_EQ(lines->describeLines(),
            std::vector<std::string>{"gpiochip1 [gpio-expander] line 5 \"QUALITY_SW\""});
}

TEST_F(GpiodV2Backend, LineNameOnNoChip) {
  BoardConfig b = rpi4();
  b.quality_switch.chip.clear();
  b.quality_switch.lines = {GpioLineRef{true, 0, "QUALITY_SW"}};
  auto sw = open(b);
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{
                "quality switch: no GPIO line named \"QUALITY_SW\" on any chip "
                "(gpiod_chip_get_line_offset_from_name on gpiochip0: ENOENT: No such file or "
                "directory); staying on the board's default preset 'medium' and trying the lines "
                "again after 0.5 s, doubling to 8 s"}));
}

TEST_F(GpiodV2Backend, ChipMissing) {
  BoardConfig b = rpi4();
  b.quality_switch.chip = "gpiochip7";
  auto sw = open(b);
  EXPECT_FALSE(sw->active());
  EXPECT_EQ(sw->currentPreset(), "medium");
  EXPECT_EQ(
      sw->takeWarnings(),
      (std::vector<std::string>{
          "quality switch: cannot open GPIO chip 'gpiochip7' "
          "(gpiod_chip_open " +
          fake_gpiod_v2::devDir() +
          "/gpiochip7: ENOENT: No such file or directory): no such "
          "chip (gpiodetect lists the chips); staying on the board's "
          "default preset 'medium' and trying the lines again after 0.5 s, doubling to 8 s"}));
}

TEST_F(GpiodV2Backend, LabelOnNoChip) {
  BoardConfig b = rpi4();
  b.quality_switch.chip = "gpio-expander";
  auto sw = open(b);
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{"quality switch: cannot open GPIO chip 'gpio-expander' (no "
                                      "chip in " +
                                      fake_gpiod_v2::devDir() +
                                      " has that label: ENOENT: No such file or directory): no "
                                      "such chip (gpiodetect lists the chips); staying on the "
                                      "board's default preset 'medium' and trying the lines again "
                                      "after 0.5 s, doubling to 8 s"}));
}

TEST_F(GpiodV2Backend, PermissionDeniedWhileLookingForTheLabel) {
  fake_gpiod_v2::failOpen("gpiochip0", EACCES);
  auto sw = open(rpi4());  // chip "pinctrl-bcm2711": a label, so every chip is opened
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{
                "quality switch: cannot open GPIO chip 'pinctrl-bcm2711' (no chip that opens has "
                "that label; gpiod_chip_open " +
                fake_gpiod_v2::devDir() +
                "/gpiochip0: EACCES: Permission denied): permission denied; add the user to the "
                "group owning /dev/gpiochip* (often 'gpio') or install a udev rule; staying on "
                "the board's default preset 'medium' and trying the lines again after 0.5 s, "
                "doubling to 8 s"}));
}

TEST_F(GpiodV2Backend, LineBusyNamesTheOtherConsumer) {
  fake_gpiod_v2::failRequest("gpiochip0", 17, EBUSY, "gpio-keys");
  auto sw = open(rpi4());
  EXPECT_FALSE(sw->active());
  EXPECT_EQ(
      sw->takeWarnings(),
      (std::vector<std::string>{
          "quality switch: gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\": cannot request "
          "the line (gpiod_chip_request_lines: EBUSY: Device or resource busy): line busy, "
          "already requested by 'gpio-keys' (gpioinfo shows it); staying on the board's "
          "default preset 'medium' and trying the lines again after 0.5 s, doubling to 8 s"}));
}

TEST_F(GpiodV2Backend, SecondSwitchOnTheSameLineIsBusyWithSkinrender) {
  auto first = open(rpi4());
  ASSERT_TRUE(first->active());
  auto second = open(rpi4());
  EXPECT_FALSE(second->active());
  const std::string w = second->takeWarnings().at(0);
  EXPECT_NE(w.find("already requested by 'skinrender'"), std::string::npos) << w;
}

TEST_F(GpiodV2Backend, SecondLineFailingReleasesTheFirst) {
  BoardConfig b = resolveBoardConfig("rk3588");
  fake_gpiod_v2::addChip("gpiochip3", "gpio3", 32);
  fake_gpiod_v2::failRequest("gpiochip3", 5, EBUSY);
  auto sw = open(b);
  EXPECT_FALSE(sw->active());
  EXPECT_FALSE(fake_gpiod_v2::lastRequest("gpiochip3", 4).requested);
  EXPECT_EQ(fake_gpiod_v2::liveRequests(), 0);
  EXPECT_EQ(fake_gpiod_v2::openChips(), 0);
}

TEST_F(GpiodV2Backend, OffsetBeyondTheChip) {
  BoardConfig b = rpi4();
  b.quality_switch.lines = {GpioLineRef{false, 99, ""}};
  auto sw = open(b);
  EXPECT_EQ(
      sw->takeWarnings(),
      (std::vector<std::string>{
          "quality switch: chip 'pinctrl-bcm2711' has no line 99 (it has 58 lines; "
          "gpiod_chip_get_line_info: EINVAL: Invalid argument); staying on the board's "
          "default preset 'medium' and trying the lines again after 0.5 s, doubling to 8 s"}));
}

TEST_F(GpiodV2Backend, KernelRejectingBiasSaysSo) {
  fake_gpiod_v2::failRequest("gpiochip0", 17, EINVAL);
  auto sw = open(rpi4());
  const std::string w = sw->takeWarnings().at(0);
  EXPECT_NE(w.find("bias needs Linux 5.5 or later, try \"bias\": \"as-is\""), std::string::npos)
      << w;
}

TEST_F(GpiodV2Backend, KernelWithoutV2RequestsSaysSoWhenNoBiasIsAsked) {
  BoardConfig b = rpi4();
  b.quality_switch.bias = GpioBias::kAsIs;
  fake_gpiod_v2::failRequest("gpiochip0", 17, EINVAL);
  auto sw = open(b);
  const std::string w = sw->takeWarnings().at(0);
  EXPECT_EQ(w.find("bias"), std::string::npos) << w;
  EXPECT_NE(w.find("libgpiod 2 needs Linux 5.10 or later"), std::string::npos) << w;
}

TEST_F(GpiodV2Backend, ChipRemovedWhileRunningKeepsThePresetAndIsReopenedWithBackoff) {
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 0);
  auto sw = open(rpi4());
  ASSERT_EQ(sw->currentPreset(), "high");
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 16 * kMs).has_value());
  fake_gpiod_v2::removeChip("gpiochip0");
  const int64_t lost = t0_ + 32 * kMs;
  EXPECT_FALSE(sw->pollPresetChange(lost).has_value());
  EXPECT_FALSE(sw->active());
  EXPECT_EQ(sw->currentPreset(), "high");
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{
                "quality switch: gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\": the GPIO chip "
                "went away (event fd reports POLLHUP; chip removed while running?); keeping "
                "preset 'high' and trying the lines again after 0.5 s, doubling to 8 s"}));
  EXPECT_EQ(fake_gpiod_v2::liveRequests(), 0) << "released at the fault, not at exit";
  EXPECT_EQ(fake_gpiod_v2::openChips(), 0);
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
  EXPECT_EQ(fake_gpiod_v2::openChips(), 0) << "a failed try holds nothing";
  EXPECT_TRUE(sw->takeWarnings().empty()) << "one warning per outage, not per try";

  // The chip comes back, its switch moved meanwhile (contact open: position 0).
  fake_gpiod_v2::restoreChip("gpiochip0");
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 1);
  EXPECT_FALSE(sw->pollPresetChange(lost + 3499 * kMs).has_value());
  EXPECT_EQ(sw->pollPresetChange(lost + 3500 * kMs), std::optional<std::string>("medium"));
  EXPECT_TRUE(sw->active());
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 3);
  EXPECT_EQ(sw->faultCounts().reopens, 1);
  EXPECT_FALSE(sw->faultCounts().lost_now);
  EXPECT_EQ(sw->takeWarnings(),
            (std::vector<std::string>{"quality switch: lines re-opened after 3 tries (outage 1); "
                                      "reads 0, preset 'medium'"}));
  EXPECT_EQ(fake_gpiod_v2::liveRequests(), 1);

  // Edges arrive through the new request.
  fake_gpiod_v2::pushEdge("gpiochip0", 17, 0, lost + 3600 * kMs);
  EXPECT_EQ(sw->pollPresetChange(lost + 3631 * kMs), std::optional<std::string>("high"));
}

TEST_F(GpiodV2Backend, EachWayTheChipGoesIsOneOutageNamedByItsCause) {
  const std::string line = "gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\": ";
  const std::pair<fake_gpiod_v2::Removal, std::string> cases[] = {
      {fake_gpiod_v2::Removal::kHangUp,
       "the GPIO chip went away (event fd reports POLLHUP; chip removed while running?)"},
      {fake_gpiod_v2::Removal::kPollError,
       "the GPIO chip went away (event fd reports POLLERR; chip removed while running?)"},
      {fake_gpiod_v2::Removal::kFdClosed,
       "the GPIO chip went away (event fd reports POLLNVAL; chip removed while running?)"},
      {fake_gpiod_v2::Removal::kReadFails,
       "cannot read events (gpiod_line_request_read_edge_events: ENODEV: No such device; chip "
       "removed while running)"}};
  for (const auto& [how, says] : cases) {
    SCOPED_TRACE(says);
    auto sw = open(rpi4());
    fake_gpiod_v2::removeChip("gpiochip0", how);
    EXPECT_FALSE(sw->pollPresetChange(t0_ + 16 * kMs).has_value());
    const std::vector<std::string> warnings = sw->takeWarnings();
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "quality switch: " + line + says +
                               "; keeping preset 'medium' and trying the lines again after "
                               "0.5 s, doubling to 8 s");
    EXPECT_EQ(fake_gpiod_v2::liveRequests(), 0);
    fake_gpiod_v2::restoreChip("gpiochip0");
    EXPECT_FALSE(sw->pollPresetChange(t0_ + 516 * kMs).has_value());
    EXPECT_TRUE(sw->active());
    EXPECT_EQ(sw->faultCounts().outages, 1);
    EXPECT_EQ(sw->faultCounts().reopens, 1);
  }
}

TEST_F(GpiodV2Backend, FailedFirstLevelReadIsAnOutageEndedByTheNextGoodRead) {
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 0);
  fake_gpiod_v2::failValueRead("gpiochip0", 17, EIO);
  auto sw = open(rpi4());
  EXPECT_FALSE(sw->active());
  EXPECT_EQ(sw->currentPreset(), "medium");
  EXPECT_EQ(
      sw->takeWarnings(),
      (std::vector<std::string>{
          "quality switch: gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\": cannot read the "
          "value (gpiod_line_request_get_value: EIO: Input/output error); staying on the board's "
          "default preset 'medium' and trying the lines again after 0.5 s, doubling to "
          "8 s"}));
  EXPECT_EQ(fake_gpiod_v2::liveRequests(), 0) << "the request is not kept half-open";
  fake_gpiod_v2::failValueRead("gpiochip0", 17, 0);
  EXPECT_EQ(sw->pollPresetChange(t0_ + 500 * kMs), std::optional<std::string>("high"));
  EXPECT_EQ(sw->faultCounts().outages, 1);
  EXPECT_EQ(sw->faultCounts().reopens, 1);
}

TEST_F(GpiodV2Backend, RequestFailingOnReopenBacksOffTo8sWithoutMoreWarnings) {
  auto sw = open(rpi4());
  fake_gpiod_v2::removeChip("gpiochip0");
  EXPECT_FALSE(sw->pollPresetChange(t0_).has_value());
  ASSERT_EQ(sw->takeWarnings().size(), 1u);
  fake_gpiod_v2::restoreChip("gpiochip0");
  fake_gpiod_v2::failRequest("gpiochip0", 17, EBUSY, "gpio-keys");
  // Tries at 0.5, 1.5, 3.5, 7.5, 15.5 and 23.5 s: the wait doubles, then stays at 8 s.
  for (int64_t t = t0_; t <= t0_ + 24000 * kMs; t += 16 * kMs) {
    EXPECT_FALSE(sw->pollPresetChange(t).has_value());
  }
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 6);
  EXPECT_TRUE(sw->takeWarnings().empty());
  EXPECT_EQ(fake_gpiod_v2::liveRequests(), 0);
  EXPECT_EQ(fake_gpiod_v2::openChips(), 0);
  fake_gpiod_v2::failRequest("gpiochip0", 17, 0);
  EXPECT_FALSE(sw->pollPresetChange(t0_ + 32000 * kMs).has_value());
  EXPECT_TRUE(sw->active());
  EXPECT_EQ(sw->faultCounts().reopen_attempts, 7);
  EXPECT_EQ(sw->faultCounts().reopens, 1);
}

TEST_F(GpiodV2Backend, ReadingLevelsAfterTheChipWentAwayIsAReadError) {
  auto lines = source();
  std::string error;
  ASSERT_TRUE(lines->open(lineRequestFor(rpi4().quality_switch), &error)) << error;
  fake_gpiod_v2::removeChip("gpiochip0");
  unsigned levels = 0;
  EXPECT_FALSE(lines->readLevels(&levels, &error));
  EXPECT_EQ(error,
            "gpiochip0 [pinctrl-bcm2711] line 17 \"GPIO17\": cannot read the value "
            "(gpiod_line_request_get_value: ENODEV: No such device)");
}

TEST_F(GpiodV2Backend, ReopenAfterTheChipReturns) {
  auto lines = source();
  std::string error;
  const GpioLineRequest request = lineRequestFor(rpi4().quality_switch);
  ASSERT_TRUE(lines->open(request, &error)) << error;
  fake_gpiod_v2::removeChip("gpiochip0");
  EXPECT_FALSE(lines->open(request, &error));
  EXPECT_EQ(fake_gpiod_v2::liveRequests(), 0) << "the old request went with the failed open";
  fake_gpiod_v2::addChip("gpiochip0", "pinctrl-bcm2711", 58);
  EXPECT_TRUE(lines->open(request, &error)) << error;
  EXPECT_EQ(fake_gpiod_v2::liveRequests(), 1);
}

TEST_F(GpiodV2Backend, GpioCheckReadsTheLinesNow) {
  fake_gpiod_v2::setPhysical("gpiochip0", 17, 0);
  const std::string text = describeSwitchNow(rpi4(), source());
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
