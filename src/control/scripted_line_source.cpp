#include "control/scripted_line_source.hpp"

#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace skin {
namespace {

// The chip is away from gone_ns until back_ns (never back: the largest time).
struct ScriptedOutage {
  int64_t gone_ns = 0;
  int64_t back_ns = std::numeric_limits<int64_t>::max();
  int script_line = 0;
};

std::string msText(int64_t ns) {
  std::ostringstream out;
  out << static_cast<double>(ns) / 1e6 << " ms";
  return out.str();
}

class ScriptedLineSource final : public GpioLineSource {
 public:
  ScriptedLineSource(unsigned initial, std::vector<EdgeEvent> events,
                     std::vector<ScriptedOutage> outages, const SimulatedClock* clock,
                     std::string path)
      : levels_(initial),
        events_(std::move(events)),
        outages_(std::move(outages)),
        clock_(clock),
        path_(std::move(path)) {}

  bool open(const GpioLineRequest& wiring, std::string* error) override {
    const int64_t now = clock_->nowNs();
    // Outages that began before now are behind us or are the present one: not reported again.
    while (next_outage_ < outages_.size() && outages_[next_outage_].gone_ns <= now) {
      ++next_outage_;
    }
    if (next_outage_ > 0 && now < outages_[next_outage_ - 1].back_ns) {
      const ScriptedOutage& o = outages_[next_outage_ - 1];
      *error = path_ + ":" + std::to_string(o.script_line) + ": the scripted GPIO chip is gone" +
               (o.back_ns == std::numeric_limits<int64_t>::max() ? std::string(" for good")
                                                                 : " until " + msText(o.back_ns)) +
               " (ENODEV)";
      return false;
    }
    // Edges scripted while the chip was away moved the switch unseen: the levels read now say so.
    while (next_ < events_.size() && events_[next_].timestamp_ns <= now) apply(events_[next_++]);
    lines_ = static_cast<unsigned>(wiring.lines.size());
    for (const EdgeEvent& e : events_) {
      if (e.bit >= lines_) {
        *error = path_ + ": an event on line " + std::to_string(e.bit) + " but the board wires " +
                 std::to_string(lines_) + " line(s)";
        return false;
      }
    }
    return true;
  }
  bool readLevels(unsigned* levels, std::string*) override {
    *levels = levels_;
    return true;
  }
  bool readEvents(std::vector<EdgeEvent>* events, std::string* error) override {
    const int64_t now = clock_->nowNs();
    if (next_outage_ < outages_.size() && outages_[next_outage_].gone_ns <= now) {
      const ScriptedOutage& o = outages_[next_outage_++];
      *error = path_ + ":" + std::to_string(o.script_line) +
               ": the scripted GPIO chip went away at " + msText(o.gone_ns) + " (ENODEV)";
      return false;
    }
    while (next_ < events_.size() && events_[next_].timestamp_ns <= now) {
      const EdgeEvent& e = events_[next_++];
      apply(e);
      events->push_back(e);
    }
    return true;
  }
  std::vector<std::string> describeLines() const override {
    return {"scripted switch " + path_ + " (" + std::to_string(lines_) + " line(s))"};
  }

 private:
  void apply(const EdgeEvent& e) {
    levels_ = e.rising ? (levels_ | (1u << e.bit)) : (levels_ & ~(1u << e.bit));
  }

  unsigned levels_;
  std::vector<EdgeEvent> events_;
  std::vector<ScriptedOutage> outages_;
  std::size_t next_ = 0;
  std::size_t next_outage_ = 0;
  unsigned lines_ = 0;
  const SimulatedClock* clock_;
  std::string path_;
};

}  // namespace

std::unique_ptr<GpioLineSource> loadScriptedLineSource(const std::string& path,
                                                       const SimulatedClock* clock) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the GPIO script");
  unsigned initial = 0;
  std::vector<EdgeEvent> events;
  std::vector<ScriptedOutage> outages;
  bool gone = false;
  std::string line;
  int number = 0;
  double last_ms = -1.0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::string first;
    if (!(fields >> first)) continue;
    if (first == "initial") {
      if (!(fields >> initial) || initial > 3)
        throw std::invalid_argument(where + "initial needs levels 0..3");
      continue;
    }
    double ms = 0;
    unsigned bit = 0;
    int level = 0;
    std::string rest;
    try {
      ms = std::stod(first);
    } catch (const std::exception&) {
      throw std::invalid_argument(where + "'" + first + "' is not a time in ms");
    }
    if (ms < last_ms) throw std::invalid_argument(where + "times must not go backwards");
    last_ms = ms;
    std::string second;
    if (!(fields >> second)) {
      throw std::invalid_argument(where + "expected '<time_ms> <line 0|1> <level 0|1>'");
    }
    if (second == "gone" || second == "back") {
      if (fields >> rest)
        throw std::invalid_argument(where + "nothing may follow '" + second + "'");
      if ((second == "gone") == gone) {
        throw std::invalid_argument(
            where + (gone ? "'gone' again before 'back'" : "'back' without a 'gone' before it"));
      }
      gone = second == "gone";
      if (gone) {
        outages.push_back(
            {static_cast<int64_t>(ms * 1e6), std::numeric_limits<int64_t>::max(), number});
      } else {
        outages.back().back_ns = static_cast<int64_t>(ms * 1e6);
      }
      continue;
    }
    std::istringstream bit_field(second);
    if (!(bit_field >> bit) || !(bit_field >> std::ws).eof() || !(fields >> level) ||
        (fields >> rest) || bit > 1 || (level != 0 && level != 1)) {
      throw std::invalid_argument(where +
                                  "expected '<time_ms> <line 0|1> <level 0|1>', "
                                  "'<time_ms> gone' or '<time_ms> back'");
    }
    events.push_back({bit, level == 1, static_cast<int64_t>(ms * 1e6)});
  }
  return std::make_unique<ScriptedLineSource>(initial, std::move(events), std::move(outages), clock,
                                              path);
}

}  // namespace skin
