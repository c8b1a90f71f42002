#include "control/scripted_line_source.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace skin {
namespace {

class ScriptedLineSource final : public GpioLineSource {
 public:
  ScriptedLineSource(unsigned initial, std::vector<EdgeEvent> events, const SimulatedClock* clock,
                     std::string path)
      : levels_(initial), events_(std::move(events)), clock_(clock), path_(std::move(path)) {}

  bool open(const GpioLineRequest& wiring, std::string* error) override {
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
  bool readEvents(std::vector<EdgeEvent>* events, std::string*) override {
    while (next_ < events_.size() && events_[next_].timestamp_ns <= clock_->nowNs()) {
      const EdgeEvent& e = events_[next_++];
      levels_ = e.rising ? (levels_ | (1u << e.bit)) : (levels_ & ~(1u << e.bit));
      events->push_back(e);
    }
    return true;
  }
  std::vector<std::string> describeLines() const override {
    return {"scripted switch " + path_ + " (" + std::to_string(lines_) + " line(s))"};
  }

 private:
  unsigned levels_;
  std::vector<EdgeEvent> events_;
  std::size_t next_ = 0;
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
    if (!(fields >> bit >> level) || (fields >> rest) || bit > 1 || (level != 0 && level != 1)) {
      throw std::invalid_argument(where + "expected '<time_ms> <line 0|1> <level 0|1>'");
    }
    if (ms < last_ms) throw std::invalid_argument(where + "times must not go backwards");
    last_ms = ms;
    events.push_back({bit, level == 1, static_cast<int64_t>(ms * 1e6)});
  }
  return std::make_unique<ScriptedLineSource>(initial, std::move(events), clock, path);
}

}  // namespace skin
