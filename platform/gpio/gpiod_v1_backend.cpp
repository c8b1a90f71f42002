// libgpiod 1.6 (Debian 12's libgpiod-dev). The lines are requested for both-edge events and
// their event fds are polled with a zero timeout once per frame, so the render loop never waits
// and the debounce works on the kernel's event timestamps, not on frame times.
#include "platform/gpio/gpiod_v1_backend.hpp"

#include <gpiod.h>
#include <poll.h>

#include <cerrno>

#include "platform/gpio/gpiod_messages.hpp"

namespace skin {

namespace {

constexpr const char* kConsumer = "skinrender";

int requestFlags(const GpioLineRequest& w) {
  int flags = 0;
  if (w.active_low) flags |= GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW;
  switch (w.bias) {
    case GpioLineBias::kAsIs:
      break;
    case GpioLineBias::kDisabled:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE;
      break;
    case GpioLineBias::kPullUp:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP;
      break;
    case GpioLineBias::kPullDown:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
      break;
  }
  return flags;
}

class GpiodV1LineSource : public GpioLineSource {
 public:
  ~GpiodV1LineSource() override { close(); }

  bool open(const GpioLineRequest& wiring, std::string* error) override {
    close();
    if (!wiring.chip.empty()) {
      errno = 0;
      chip_ = gpiod_chip_open_lookup(wiring.chip.c_str());
      if (chip_ == nullptr) {
        const int err = errno ? errno : ENOENT;
        *error = "cannot open GPIO chip '" + wiring.chip +
                 "' (gpiod_chip_open_lookup: " + errnoText(err) + ")" + chipOpenHint(err);
        return false;
      }
    }
    for (size_t i = 0; i < wiring.lines.size(); ++i) {
      if (!openLine(wiring, wiring.lines[i], error)) {
        close();
        return false;
      }
    }
    return true;
  }

  bool readLevels(unsigned* levels, std::string* error) override {
    unsigned out = 0;
    for (size_t i = 0; i < lines_.size(); ++i) {
      errno = 0;
      const int v = gpiod_line_get_value(lines_[i].line);
      if (v < 0) {
        *error = lines_[i].label +
                 ": cannot read the value (gpiod_line_get_value: " + errnoText(errno) + ")";
        return false;
      }
      if (v) out |= 1u << i;
    }
    *levels = out;
    return true;
  }

  bool readEvents(std::vector<EdgeEvent>* events, std::string* error) override {
    const int64_t mono = monotonicNowNs();
    const int64_t real = realtimeNowNs();
    for (size_t i = 0; i < lines_.size(); ++i) {
      // Drain what is queued; poll before every read because a read on an empty queue blocks.
      for (;;) {
        const EventFdState state = pollEventFd(lines_[i].fd, lines_[i].label, error);
        if (state == EventFdState::kLost) return false;
        if (state == EventFdState::kEmpty) break;
        gpiod_line_event buf[16];
        errno = 0;
        const int n = gpiod_line_event_read_fd_multiple(lines_[i].fd, buf, 16);
        if (n < 0) {
          *error = eventReadFailedText(lines_[i].label, "gpiod_line_event_read_fd_multiple", errno);
          return false;
        }
        for (int k = 0; k < n; ++k) {
          const int64_t ts = int64_t{buf[k].ts.tv_sec} * 1000000000 + buf[k].ts.tv_nsec;
          events->push_back({static_cast<unsigned>(i),
                             buf[k].event_type == GPIOD_LINE_EVENT_RISING_EDGE,
                             eventTimeToMonotonicNs(ts, mono, real)});
        }
        if (n == 0) break;
      }
    }
    return true;
  }

  void close() override {
    for (Line& l : lines_) {
      gpiod_line_release(l.line);
      if (l.owns_chip) gpiod_line_close_chip(l.line);
    }
    lines_.clear();
    if (chip_ != nullptr) gpiod_chip_close(chip_);
    chip_ = nullptr;
  }

  std::vector<std::string> describeLines() const override {
    std::vector<std::string> out;
    for (const Line& l : lines_) out.push_back(l.label);
    return out;
  }

 private:
  struct Line {
    gpiod_line* line = nullptr;
    bool owns_chip = false;  // found with gpiod_line_find: its chip is closed with the line
    int fd = -1;
    std::string label;  // `gpiochip0 [pinctrl-bcm2711] line 17 "GPIO17"`
  };

  static std::string describeLine(gpiod_line* line) {
    gpiod_chip* chip = gpiod_line_get_chip(line);
    std::string s = std::string(gpiod_chip_name(chip)) + " [" + gpiod_chip_label(chip) + "] line " +
                    std::to_string(gpiod_line_offset(line));
    const char* name = gpiod_line_name(line);
    if (name != nullptr && *name != '\0') s += std::string(" \"") + name + "\"";
    return s;
  }

  bool openLine(const GpioLineRequest& w, const GpioLineId& ref, std::string* error) {
    Line l;
    errno = 0;
    if (!ref.by_name) {
      l.line = gpiod_chip_get_line(chip_, ref.offset);
      if (l.line == nullptr) {
        *error = "chip '" + w.chip + "' has no line " + std::to_string(ref.offset) + " (it has " +
                 std::to_string(gpiod_chip_num_lines(chip_)) +
                 " lines; gpiod_chip_get_line: " + errnoText(errno ? errno : EINVAL) + ")";
        return false;
      }
    } else if (chip_ != nullptr) {
      l.line = gpiod_chip_find_line(chip_, ref.name.c_str());
      if (l.line == nullptr) {
        *error = "chip '" + w.chip + "' has no line named \"" + ref.name +
                 "\" (gpiod_chip_find_line: " + errnoText(errno ? errno : ENOENT) + ")";
        return false;
      }
    } else {
      l.line = gpiod_line_find(ref.name.c_str());
      if (l.line == nullptr) {
        *error = "no GPIO line named \"" + ref.name +
                 "\" on any chip (gpiod_line_find: " + errnoText(errno ? errno : ENOENT) + ")";
        return false;
      }
      l.owns_chip = true;
    }
    l.label = describeLine(l.line);

    gpiod_line_request_config config{};
    config.consumer = kConsumer;
    config.request_type = GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES;
    config.flags = requestFlags(w);
    errno = 0;
    if (gpiod_line_request(l.line, &config, 0) != 0) {
      const int err = errno;
      *error = l.label + ": cannot request the line (gpiod_line_request: " + errnoText(err) + ")" +
               requestHint(err, l.line, w);
      if (l.owns_chip) gpiod_line_close_chip(l.line);
      return false;
    }
    l.fd = gpiod_line_event_get_fd(l.line);
    if (l.fd < 0) {
      *error = l.label + ": no event fd after the request (gpiod_line_event_get_fd)";
      gpiod_line_release(l.line);
      if (l.owns_chip) gpiod_line_close_chip(l.line);
      return false;
    }
    lines_.push_back(l);
    return true;
  }

  static std::string requestHint(int err, gpiod_line* line, const GpioLineRequest& w) {
    if (err == EBUSY) return lineBusyHint(gpiod_line_consumer(line));
    if (err == EACCES || err == EPERM) return ": permission denied";
    if (err == EINVAL && w.bias != GpioLineBias::kAsIs) return biasRejectedHint();
    return "";
  }

  gpiod_chip* chip_ = nullptr;
  std::vector<Line> lines_;
};

}  // namespace

std::unique_ptr<GpioLineSource> makeGpiodV1LineSource() {
  return std::make_unique<GpiodV1LineSource>();
}

}  // namespace skin
