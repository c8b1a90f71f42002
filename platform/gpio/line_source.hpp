// Reading GPIO lines: which lines to request (by offset on a chip, or by name), their levels
// and their edges. This layer knows nothing of boards or presets; the quality switch
// (control/quality_switch.hpp) turns a board's wiring into a GpioLineRequest.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace skin {

enum class GpioLineBias { kAsIs, kDisabled, kPullUp, kPullDown };
const char* gpioLineBiasName(GpioLineBias b);

// One line: by offset on the request's chip, or by line name as `gpiofind` resolves it.
struct GpioLineId {
  bool by_name = false;
  unsigned offset = 0;
  std::string name;
  std::string describe() const;  // "17" or "\"QUALITY0\""
};

// Lines requested together as inputs with both-edge events; lines[i] is bit i of a level word.
struct GpioLineRequest {
  std::string chip;  // name, path, number or label; may be empty when every line is by name
  std::vector<GpioLineId> lines;
  bool active_low = false;
  GpioLineBias bias = GpioLineBias::kAsIs;
};

// One edge on one requested line. Levels are logical (active-low already applied by the
// backend), timestamps are CLOCK_MONOTONIC nanoseconds.
struct EdgeEvent {
  unsigned bit = 0;  // which line: 0 = lines[0] (bit 0), 1 = lines[1] (bit 1)
  bool rising = false;
  int64_t timestamp_ns = 0;
};

// Where the lines come from: libgpiod 1.6 (gpiod_v1_backend.cpp), libgpiod 2.x
// (gpiod_v2_backend.cpp), a build without libgpiod, or a scripted source. Every call is
// non-blocking. After the lines are lost the quality switch calls close() and, later, open()
// again: a source must be re-openable.
class GpioLineSource {
 public:
  virtual ~GpioLineSource() = default;
  // Requests the lines as inputs with both-edge events; false with a one-line reason.
  virtual bool open(const GpioLineRequest& request, std::string* error) = 0;
  // Logical levels now (active-low applied), bit i = lines[i].
  virtual bool readLevels(unsigned* levels, std::string* error) = 0;
  // Appends the edges queued since the last call, never waiting for one. false when the lines
  // are lost (chip removed, read error), with the reason.
  virtual bool readEvents(std::vector<EdgeEvent>* events, std::string* error) = 0;
  // Releases the lines and the chip now (open() does so first too). A source holding nothing
  // keeps the default.
  virtual void close() {}
  // What open() resolved, e.g. `gpiochip0 [pinctrl-bcm2711] line 17 "GPIO17"`, one per line.
  virtual std::vector<std::string> describeLines() const = 0;
};

// The libgpiod backend the build chose at configure time (1.6 or 2.x, see SKIN_GPIOD_API),
// otherwise a source whose open() says it was built without libgpiod.
std::unique_ptr<GpioLineSource> makeSystemLineSource();

// What makeSystemLineSource() reads the lines with, for `gpio-check` and the stats: "libgpiod
// 1.6.3" / "libgpiod 2.2.4" (the version of the library loaded at run time) or "none (built
// without libgpiod)".
const char* gpioBackendName();

int64_t monotonicNowNs();
int64_t realtimeNowNs();

// Kernels before 5.7 stamp v1 line events with CLOCK_REALTIME, later ones with CLOCK_MONOTONIC.
// Given both clocks now, returns the event time on the monotonic clock.
int64_t eventTimeToMonotonicNs(int64_t event_ns, int64_t monotonic_now_ns, int64_t realtime_now_ns);

// errno by name ("EBUSY"), for one-line messages.
const char* errnoName(int err);

}  // namespace skin
