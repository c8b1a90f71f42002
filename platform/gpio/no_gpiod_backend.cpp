// The line source of a build without libgpiod: the switch reports why and the board's default
// preset stays.
#include "platform/gpio/line_source.hpp"

namespace skin {

namespace {

class NoGpiodLineSource : public GpioLineSource {
 public:
  bool open(const GpioLineRequest&, std::string* error) override {
    *error =
        "skinrender was built without libgpiod (no libgpiod 1.x or 2.x found by pkg-config "
        "at configure time)";
    return false;
  }
  bool readLevels(unsigned*, std::string* error) override { return open({}, error); }
  bool readEvents(std::vector<EdgeEvent>*, std::string* error) override { return open({}, error); }
  std::vector<std::string> describeLines() const override { return {}; }
};

}  // namespace

std::unique_ptr<GpioLineSource> makeSystemLineSource() {
  return std::make_unique<NoGpiodLineSource>();
}

const char* gpioBackendName() {
  return "none (built without libgpiod)";
}

}  // namespace skin
