// The switch logic fed with scripted edges: what a contact does (bounce, toggle, a 2-bit rotary
// move) and which preset the frame loop sees, and when.
#include <gtest/gtest.h>

#include <deque>
#include <fstream>
#include <stdexcept>

#include "config/board_catalog.hpp"
#include "control/quality_switch.hpp"
#include "control/scripted_line_source.hpp"

namespace skin {
namespace {

constexpr int64_t kMs = 1000000;
constexpr int64_t kT0 = 1000 * kMs;

// Debounce time of the switch boards in these tests.
constexpr int kDebounceMs = 20;

// A GpioLineSource driven by the test, standing where the libgpiod backend stands.
class ScriptedSource : public GpioLineSource {
 public:
  struct Script {
    unsigned initial_levels = 0;
    std::string open_error;
    std::deque<EdgeEvent> pending;
    std::string read_error;    // set to make the next readEvents fail (chip removed)
    std::string levels_error;  // set to make readLevels fail
    int reads = 0;
    int opens = 0;
    int closes = 0;
  };
  explicit ScriptedSource(Script* script) : s_(script) {}
  bool open(const GpioLineRequest&, std::string* error) override {
    ++s_->opens;
    *error = s_->open_error;
    return s_->open_error.empty();
  }
  bool readLevels(unsigned* levels, std::string* error) override {
    if (!s_->levels_error.empty()) {
      *error = s_->levels_error;
      return false;
    }
    *levels = s_->initial_levels;
    return true;
  }
  void close() override { ++s_->closes; }
  bool readEvents(std::vector<EdgeEvent>* events, std::string* error) override {
    ++s_->reads;
    if (!s_->read_error.empty()) {
      *error = s_->read_error;
      return false;
    }
    events->insert(events->end(), s_->pending.begin(), s_->pending.end());
    s_->pending.clear();
    return true;
  }
  std::vector<std::string> describeLines() const override { return {"scripted line 17"}; }

 private:
  Script* s_;
};

BoardConfig board(std::vector<std::string> positions, size_t lines) {
  BoardConfig b = resolveBoardConfig("generic-mesa");
  b.quality_switch.enabled = true;
  b.quality_switch.chip = "gpiochip0";
  b.quality_switch.lines.clear();
  for (size_t i = 0; i < lines; ++i)
    b.quality_switch.lines.push_back({false, 17u + unsigned(i), ""});
  b.quality_switch.positions = std::move(positions);
  b.quality_switch.debounce_ms = kDebounceMs;
  return b;
}

struct Rig {
  ScriptedSource::Script script;
  std::unique_ptr<QualitySwitch> sw;
  Rig(const BoardConfig& b, unsigned initial) {
    script.initial_levels = initial;
    sw = std::make_unique<QualitySwitch>(b, std::make_unique<ScriptedSource>(&script), kT0);
  }
  void edge(unsigned bit, bool rising, int64_t t) { script.pending.push_back({bit, rising, t}); }
  std::optional<std::string> frame(int64_t t) { return sw->pollPresetChange(t); }
};

// --- SelectorDebouncer on its own. ----------------------------------------------------------

TEST(SelectorDebouncer, StartUpLevelsAreSettledAtOnce) {
  SelectorDebouncer d(2, 20 * kMs);
  d.reset(0b10, kT0);
  EXPECT_EQ(d.settledPosition(kT0), 2u);
}

TEST(SelectorDebouncer, PositionSettlesExactlyOneDebounceAfterTheLastEdge) {
  SelectorDebouncer d(1, 20 * kMs);
  d.reset(0, kT0);
  d.onEdge({0, true, kT0 + 100 * kMs});
  EXPECT_FALSE(d.settledPosition(kT0 + 119 * kMs).has_value());
  EXPECT_EQ(d.settledPosition(kT0 + 120 * kMs), 1u);
}

TEST(SelectorDebouncer, TheLevelAfterTheEdgeCountsSoADoubledEventCannotInvert) {
  SelectorDebouncer d(1, 0);
  d.reset(0, kT0);
  d.onEdge({0, true, kT0 + 1});
  d.onEdge({0, true, kT0 + 2});
  EXPECT_EQ(d.settledPosition(kT0 + 3), 1u);
}

TEST(SelectorDebouncer, EdgesOfAnUnwiredBitAreIgnored) {
  SelectorDebouncer d(1, 0);
  d.reset(0, kT0);
  d.onEdge({1, true, kT0 + 1});
  EXPECT_EQ(d.settledPosition(kT0 + 2), 0u);
}

TEST(EventClock, MonotonicStampsAreKept) {
  const int64_t mono = 5000 * kMs, real = 1700000000LL * 1000 * kMs;
  EXPECT_EQ(eventTimeToMonotonicNs(mono - 3 * kMs, mono, real), mono - 3 * kMs);
}

TEST(EventClock, RealtimeStampsOfOldKernelsAreMovedToTheMonotonicClock) {
  const int64_t mono = 5000 * kMs, real = 1700000000LL * 1000 * kMs;
  EXPECT_EQ(eventTimeToMonotonicNs(real - 3 * kMs, mono, real), mono - 3 * kMs);
}

// --- QualitySwitch: the preset the frame loop sees. -------------------------------------------

TEST(QualitySwitch, StartUpPositionSelectsTheInitialPreset) {
  Rig off(board({"medium", "high"}, 1), 0);
  EXPECT_EQ(off.sw->currentPreset(), "medium");
  Rig on(board({"medium", "high"}, 1), 1);
  EXPECT_EQ(on.sw->currentPreset(), "high");
  EXPECT_TRUE(on.sw->active());
  EXPECT_TRUE(on.sw->takeWarnings().empty());
  EXPECT_FALSE(on.frame(kT0 + 16 * kMs).has_value()) << "no change without an edge";
}

TEST(QualitySwitch, BounceShorterThanDebounceBackToTheSameLevelChangesNothing) {
  Rig r(board({"medium", "high"}, 1), 0);
  // A knock on the contact: 3 ms of chatter, ending open again.
  r.edge(0, true, kT0 + 100 * kMs);
  r.edge(0, false, kT0 + 101 * kMs);
  r.edge(0, true, kT0 + 102 * kMs);
  r.edge(0, false, kT0 + 103 * kMs);
  for (int64_t t = kT0 + 104 * kMs; t < kT0 + 400 * kMs; t += 16 * kMs) {
    EXPECT_FALSE(r.frame(t).has_value()) << "at " << (t - kT0) / kMs << " ms";
  }
  EXPECT_EQ(r.sw->currentPreset(), "medium");
}

TEST(QualitySwitch, BouncingPressTakesEffectOneDebounceAfterTheLastBounce) {
  Rig r(board({"medium", "high"}, 1), 0);
  r.edge(0, true, kT0 + 100 * kMs);
  r.edge(0, false, kT0 + 102 * kMs);
  r.edge(0, true, kT0 + 105 * kMs);  // last bounce: closed from here on
  EXPECT_FALSE(r.frame(kT0 + 110 * kMs).has_value());
  EXPECT_FALSE(r.frame(kT0 + 124 * kMs).has_value());
  EXPECT_EQ(r.frame(kT0 + 125 * kMs), std::optional<std::string>("high"));
  EXPECT_FALSE(r.frame(kT0 + 141 * kMs).has_value()) << "reported once, at one frame boundary";
}

TEST(QualitySwitch, PulsesLongerThanDebounceEachTakeEffect) {
  Rig r(board({"medium", "high"}, 1), 0);
  std::vector<std::string> seen;
  r.edge(0, true, kT0 + 100 * kMs);
  r.edge(0, false, kT0 + 150 * kMs);  // 50 ms closed: longer than the 20 ms debounce
  r.edge(0, true, kT0 + 200 * kMs);
  int64_t t = kT0 + 100 * kMs;
  std::deque<EdgeEvent> later;
  later.swap(r.script.pending);
  for (; t < kT0 + 400 * kMs; t += 5 * kMs) {
    while (!later.empty() && later.front().timestamp_ns <= t) {  // events arrive as they happen
      r.script.pending.push_back(later.front());
      later.pop_front();
    }
    if (auto p = r.frame(t)) seen.push_back(*p + "@" + std::to_string((t - kT0) / kMs));
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"high@120", "medium@170", "high@220"}));
}

TEST(QualitySwitch, RapidTogglingNeverSettlesUntilItStops) {
  Rig r(board({"medium", "high"}, 1), 0);
  int64_t t = kT0 + 100 * kMs;
  bool level = false;
  for (int i = 0; i < 41; ++i, t += 10 * kMs) {  // a 10 ms toggle for 400 ms, ends closed
    level = !level;
    r.edge(0, level, t);
    EXPECT_FALSE(r.frame(t + 5 * kMs).has_value()) << "toggle " << i;
  }
  const int64_t last = t - 10 * kMs;
  EXPECT_FALSE(r.frame(last + 19 * kMs).has_value());
  EXPECT_EQ(r.frame(last + 20 * kMs), std::optional<std::string>("high"));
}

TEST(QualitySwitch, TwoBitMoveSkipsTheInBetweenCode) {
  Rig r(board({"low", "medium", "high", "high"}, 2), 0b00);
  EXPECT_EQ(r.sw->currentPreset(), "low");
  // 00 -> 11: bit 0 closes 3 ms before bit 1, so 01 (medium) exists for 3 ms only.
  r.edge(0, true, kT0 + 100 * kMs);
  EXPECT_FALSE(r.frame(kT0 + 102 * kMs).has_value());
  r.edge(1, true, kT0 + 103 * kMs);
  EXPECT_FALSE(r.frame(kT0 + 118 * kMs).has_value());
  EXPECT_FALSE(r.frame(kT0 + 122 * kMs).has_value()) << "20 ms after bit 0 but not after bit 1";
  EXPECT_EQ(r.frame(kT0 + 123 * kMs), std::optional<std::string>("high"));
}

TEST(QualitySwitch, TwoBitGrayCodeRotaryVisitsEveryPosition) {
  BoardConfig b = board({"low", "medium", "high", "high"}, 2);
  b.presets.push_back(b.preset("high"));
  b.presets.back().name = "ultra";
  b.quality_switch.positions = {"low", "medium", "ultra", "high"};
  Rig r(b, 0b00);
  std::vector<std::string> seen;
  // Gray code 00 -> 01 -> 11 -> 10 -> 00, 100 ms per detent.
  const struct {
    unsigned bit;
    bool rising;
  } steps[] = {{0, true}, {1, true}, {0, false}, {1, false}};
  int64_t t = kT0;
  for (const auto& s : steps) {
    t += 100 * kMs;
    r.edge(s.bit, s.rising, t);
    if (auto p = r.frame(t + 25 * kMs)) seen.push_back(*p);
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"medium", "high", "ultra", "low"}));
}

TEST(QualitySwitch, TwoPositionsWithTheSamePresetAreNoChange) {
  Rig r(board({"low", "medium", "high", "high"}, 2), 0b11);
  EXPECT_EQ(r.sw->currentPreset(), "high");
  r.edge(0, false, kT0 + 100 * kMs);  // 11 -> 10: also "high"
  EXPECT_FALSE(r.frame(kT0 + 200 * kMs).has_value());
}

TEST(QualitySwitch, ZeroDebounceTakesEffectAtTheNextFrame) {
  BoardConfig b = board({"medium", "high"}, 1);
  b.quality_switch.debounce_ms = 0;
  Rig r(b, 0);
  r.edge(0, true, kT0 + 100 * kMs);
  EXPECT_EQ(r.frame(kT0 + 100 * kMs), std::optional<std::string>("high"));
}

TEST(QualitySwitch, BoardWithoutSwitchNeverOpensTheSource) {
  BoardConfig b = resolveBoardConfig("generic-mesa");
  ScriptedSource::Script script;
  QualitySwitch sw(b, std::make_unique<ScriptedSource>(&script), kT0);
  EXPECT_FALSE(sw.active());
  EXPECT_EQ(sw.currentPreset(), "medium");
  EXPECT_FALSE(sw.pollPresetChange(kT0 + kMs).has_value());
  EXPECT_EQ(script.reads, 0);
  EXPECT_TRUE(sw.takeWarnings().empty());
}

TEST(QualitySwitch, OpenFailureIsOneWarningAndTheDefaultPresetUntilTheLinesOpen) {
  ScriptedSource::Script script;
  script.open_error = "cannot open GPIO chip 'gpiochip0' (ENOENT)";
  script.initial_levels = 1;
  QualitySwitch sw(board({"medium", "high"}, 1), std::make_unique<ScriptedSource>(&script), kT0);
  EXPECT_FALSE(sw.active());
  EXPECT_EQ(sw.currentPreset(), "medium");
  EXPECT_EQ(sw.takeWarnings(),
            (std::vector<std::string>{"quality switch: cannot open GPIO chip 'gpiochip0' "
                                      "(ENOENT); staying on the board's default preset 'medium' "
                                      "and trying the lines again after 0.5 s, doubling to 8 s"}));
  EXPECT_FALSE(sw.pollPresetChange(kT0 + kMs).has_value());
  EXPECT_EQ(script.opens, 1);
  EXPECT_FALSE(sw.pollPresetChange(kT0 + 500 * kMs).has_value());
  EXPECT_EQ(script.opens, 2);
  EXPECT_EQ(sw.faultCounts().outages, 1);
  EXPECT_EQ(sw.faultCounts().reopen_attempts, 1);
  EXPECT_TRUE(sw.takeWarnings().empty());
  // The chip appears (a late driver, a plugged-in expander): the switch takes over.
  script.open_error.clear();
  EXPECT_EQ(sw.pollPresetChange(kT0 + 1500 * kMs), std::optional<std::string>("high"));
  EXPECT_TRUE(sw.active());
  EXPECT_EQ(sw.faultCounts().reopens, 1);
  EXPECT_EQ(sw.takeWarnings(),
            (std::vector<std::string>{"quality switch: lines re-opened after 2 tries (outage 1); "
                                      "reads 1, preset 'high'"}));
}

TEST(QualitySwitch, LosingTheLinesWhileRunningKeepsThePresetWarnsOnceAndReopens) {
  Rig r(board({"medium", "high"}, 1), 1);
  EXPECT_EQ(r.sw->currentPreset(), "high");
  r.script.read_error = "gpiochip0 line 17: the GPIO chip went away";
  r.script.open_error = "cannot open GPIO chip 'gpiochip0' (ENOENT)";
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(r.frame(kT0 + i * 16 * kMs).has_value());
  EXPECT_EQ(r.script.reads, 1) << "a lost switch is not polled, only re-opened";
  EXPECT_EQ(r.script.closes, 1 + r.sw->faultCounts().reopen_attempts)
      << "the lines are released at the loss and after every failed try";
  EXPECT_EQ(r.sw->faultCounts().reopen_attempts, 2) << "at 0.5 s and 1.5 s after the loss";
  EXPECT_FALSE(r.sw->active());
  EXPECT_EQ(r.sw->currentPreset(), "high");
  EXPECT_EQ(r.sw->takeWarnings(),
            (std::vector<std::string>{"quality switch: gpiochip0 line 17: the GPIO chip went "
                                      "away; keeping preset 'high' and trying the lines again "
                                      "after 0.5 s, doubling to 8 s"}));
  EXPECT_NE(r.sw->describe().find(": lost (cannot open GPIO chip 'gpiochip0' (ENOENT)), trying "
                                  "again with back-off; preset 'high'"),
            std::string::npos)
      << r.sw->describe();
  // Back at the same position: no preset change, one line saying so, polled again.
  r.script.read_error.clear();
  r.script.open_error.clear();
  EXPECT_FALSE(r.frame(kT0 + 3520 * kMs).has_value());  // the third try: 2 s after the second
  EXPECT_TRUE(r.sw->active());
  EXPECT_EQ(r.sw->takeWarnings().size(), 1u);
  r.edge(0, false, kT0 + 3600 * kMs);
  EXPECT_EQ(r.frame(kT0 + 3700 * kMs), std::optional<std::string>("medium"));
  // A second outage is counted as such and starts the back-off afresh at 0.5 s.
  r.script.read_error = "gpiochip0 line 17: the GPIO chip went away";
  EXPECT_FALSE(r.frame(kT0 + 4000 * kMs).has_value());
  r.script.read_error.clear();
  r.script.initial_levels = 0;  // where the edge above left the switch
  EXPECT_FALSE(r.frame(kT0 + 4499 * kMs).has_value());
  EXPECT_TRUE(r.sw->faultCounts().lost_now);
  EXPECT_FALSE(r.frame(kT0 + 4500 * kMs).has_value());
  EXPECT_EQ(r.sw->faultCounts().outages, 2);
  EXPECT_EQ(r.sw->faultCounts().reopens, 2);
  EXPECT_FALSE(r.sw->faultCounts().lost_now);
}

TEST(QualitySwitch, FailedFirstLevelReadReleasesTheLinesAndIsRetried) {
  ScriptedSource::Script script;
  script.levels_error = "gpiochip0 line 17: cannot read the value (EIO)";
  script.initial_levels = 1;
  QualitySwitch sw(board({"medium", "high"}, 1), std::make_unique<ScriptedSource>(&script), kT0);
  EXPECT_FALSE(sw.active());
  EXPECT_EQ(script.closes, 2) << "after the failed read, and once more as the outage begins";
  EXPECT_EQ(sw.takeWarnings().size(), 1u);
  script.levels_error.clear();
  EXPECT_EQ(sw.pollPresetChange(kT0 + 500 * kMs), std::optional<std::string>("high"));
}

TEST(ReopenBackoff, HalfASecondDoublingToEightSeconds) {
  ReopenBackoff b;
  b.start(kT0);
  EXPECT_FALSE(b.due(kT0 + 499 * kMs));
  EXPECT_TRUE(b.due(kT0 + 500 * kMs));
  std::vector<int64_t> waits_ms;
  int64_t t = kT0 + 500 * kMs;
  for (int i = 0; i < 7; ++i) {
    b.failed(t);
    waits_ms.push_back((b.nextTryNs() - t) / kMs);
    t = b.nextTryNs();
  }
  EXPECT_EQ(waits_ms, (std::vector<int64_t>{1000, 2000, 4000, 8000, 8000, 8000, 8000}));
  b.start(t);  // a new outage starts from the first delay again
  EXPECT_EQ(b.delayNs(), ReopenBackoff::kFirstDelayNs);
}

// The --gpio-script source: `gone` and `back` rehearse a chip that disappears and returns.
std::string writeScript(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ScriptedLineSource, ChipGoneAndBackIsOneOutageAndTheMovedSwitchCounts) {
  const std::string path = writeScript("switch_gone_back.txt",
                                       "initial 1\n"
                                       "1000 gone\n"
                                       "1200 0 0   # moved while the chip is away\n"
                                       "2000 back\n"
                                       "3000 0 1\n");
  SimulatedClock clock;
  QualitySwitch sw(board({"medium", "high"}, 1), loadScriptedLineSource(path, &clock), 0);
  ASSERT_TRUE(sw.active());
  EXPECT_EQ(sw.currentPreset(), "high");
  std::vector<std::string> changes;
  for (int frame = 0; frame <= 200; ++frame) {  // 20 fps: 10 s
    clock.setMs(frame * 50.0);
    if (auto change = sw.pollPresetChange(clock.nowNs())) {
      changes.push_back(std::to_string(frame * 50) + " ms: " + *change);
    }
  }
  // Lost at 1000 ms; tries at 1500 ms (still gone) and 2500 ms (back, reads 0); the 3000 ms
  // edge settles one debounce later.
  EXPECT_EQ(changes, (std::vector<std::string>{"2500 ms: medium", "3050 ms: high"}));
  EXPECT_EQ(sw.faultCounts().outages, 1);
  EXPECT_EQ(sw.faultCounts().reopen_attempts, 2);
  EXPECT_EQ(sw.faultCounts().reopens, 1);
  const std::vector<std::string> warnings = sw.takeWarnings();
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], "quality switch: " + path +
                             ":2: the scripted GPIO chip went away at 1000 ms (ENODEV); keeping "
                             "preset 'high' and trying the lines again after 0.5 s, doubling to "
                             "8 s");
  EXPECT_EQ(warnings[1],
            "quality switch: lines re-opened after 2 tries (outage 1); reads 0, preset 'medium'");
}

TEST(ScriptedLineSource, ChipGoneForGoodKeepsThePreset) {
  const std::string path = writeScript("switch_gone.txt", "initial 1\n100 gone\n");
  SimulatedClock clock;
  QualitySwitch sw(board({"medium", "high"}, 1), loadScriptedLineSource(path, &clock), 0);
  for (int frame = 0; frame <= 600; ++frame) {  // 60 s at 10 fps
    clock.setMs(frame * 100.0);
    EXPECT_FALSE(sw.pollPresetChange(clock.nowNs()).has_value());
  }
  EXPECT_EQ(sw.currentPreset(), "high");
  EXPECT_TRUE(sw.faultCounts().lost_now);
  EXPECT_EQ(sw.faultCounts().reopen_attempts, 10);  // 0.6, 1.6, 3.6, 7.6, then every 8 s
  EXPECT_NE(sw.describe().find("the scripted GPIO chip is gone for good (ENODEV)"),
            std::string::npos)
      << sw.describe();
}

TEST(ScriptedLineSource, MalformedOutagesNameTheLine) {
  SimulatedClock clock;
  const std::pair<const char*, const char*> cases[] = {
      {"100 back\n", ":1: 'back' without a 'gone' before it"},
      {"100 gone\n200 gone\n", ":2: 'gone' again before 'back'"},
      {"100 gone now\n", ":1: nothing may follow 'gone'"},
      {"100 2 1\n",
       ":1: expected '<time_ms> <line 0|1> <level 0|1>', '<time_ms> gone' or "
       "'<time_ms> back'"}};
  for (const auto& [text, says] : cases) {
    const std::string path = writeScript("switch_bad.txt", text);
    try {
      loadScriptedLineSource(path, &clock);
      ADD_FAILURE() << text << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), path + says) << text;
    }
  }
}

TEST(GpioCheck, DescribesWiringLevelsAndTheSelectedPreset) {
  ScriptedSource::Script script;
  script.initial_levels = 1;
  const BoardConfig b = board({"medium", "high"}, 1);
  EXPECT_EQ(describeSwitchNow(b, std::make_unique<ScriptedSource>(&script)),
            "board 'generic-mesa' (board_configs/generic-mesa.json (built in))\n"
            "wiring: chip 'gpiochip0', line 17 (bit 0), active-low, bias pull-up, debounce 20 "
            "ms\n"
            "bit 0: scripted line 17 reads 1 (logical: the physical level is inverted, "
            "active-low)\n"
            "position 1 (1) selects preset 'high'\n");
}

TEST(GpioCheck, SaysWhyTheSwitchCannotBeRead) {
  ScriptedSource::Script script;
  script.open_error = "cannot open GPIO chip 'gpiochip0' (ENOENT)";
  const std::string text =
      describeSwitchNow(board({"medium", "high"}, 1), std::make_unique<ScriptedSource>(&script));
  EXPECT_NE(text.find("cannot read the switch: cannot open GPIO chip 'gpiochip0' (ENOENT)\n"
                      "skinrender would stay on the default preset 'medium'\n"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace skin
