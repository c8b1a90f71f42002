// libgpiod 2.x. The same semantics as the 1.6 backend (gpiod_v1_backend.cpp): every line is
// requested on its own as an input with both-edge events, so a fault names its line and lines
// found by name may sit on different chips; each request's fd is polled with a zero timeout
// before its events are read, so the render loop never waits. 2.x has no chip lookup by
// number/label and no gpiofind, so both are done here by listing the device folder.
#include "platform/gpio/gpiod_v2_backend.hpp"

#include <gpiod.h>
#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <filesystem>
#include <utility>
#include <vector>

#include "platform/gpio/gpiod_messages.hpp"

namespace skin {

namespace {

constexpr const char* kConsumer = "skinrender";
constexpr size_t kEventBufferCapacity = 16;

// Every 2.x object is owned through one of these; `Free` is the library's release call.
template <auto Free>
struct FreedWith {
  template <typename T>
  void operator()(T* p) const {
    Free(p);
  }
};
using ChipPtr = std::unique_ptr<gpiod_chip, FreedWith<gpiod_chip_close>>;
using ChipInfoPtr = std::unique_ptr<gpiod_chip_info, FreedWith<gpiod_chip_info_free>>;
using LineInfoPtr = std::unique_ptr<gpiod_line_info, FreedWith<gpiod_line_info_free>>;
using LineSettingsPtr = std::unique_ptr<gpiod_line_settings, FreedWith<gpiod_line_settings_free>>;
using LineConfigPtr = std::unique_ptr<gpiod_line_config, FreedWith<gpiod_line_config_free>>;
using RequestConfigPtr =
    std::unique_ptr<gpiod_request_config, FreedWith<gpiod_request_config_free>>;
using LineRequestPtr = std::unique_ptr<gpiod_line_request, FreedWith<gpiod_line_request_release>>;
using EdgeEventBufferPtr =
    std::unique_ptr<gpiod_edge_event_buffer, FreedWith<gpiod_edge_event_buffer_free>>;

gpiod_line_bias biasOf(GpioLineBias b) {
  switch (b) {
    case GpioLineBias::kAsIs:
      return GPIOD_LINE_BIAS_AS_IS;
    case GpioLineBias::kDisabled:
      return GPIOD_LINE_BIAS_DISABLED;
    case GpioLineBias::kPullUp:
      return GPIOD_LINE_BIAS_PULL_UP;
    case GpioLineBias::kPullDown:
      return GPIOD_LINE_BIAS_PULL_DOWN;
  }
  return GPIOD_LINE_BIAS_AS_IS;
}

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// A libgpiod call that failed, and its errno.
struct Failure {
  std::string call;  // "gpiod_chip_open /dev/gpiochip0"
  int err = 0;
  std::string text() const { return call + ": " + errnoText(err); }
};

// An open chip and what describeLines() says of it.
struct OpenChip {
  ChipPtr chip;
  std::string name;   // "gpiochip0"
  std::string label;  // "pinctrl-bcm2711"
  size_t num_lines = 0;
};

bool openChipAt(const std::string& path, OpenChip* out, Failure* failure) {
  errno = 0;
  ChipPtr chip(gpiod_chip_open(path.c_str()));
  if (!chip) {
    *failure = {"gpiod_chip_open " + path, errno ? errno : ENOENT};
    return false;
  }
  errno = 0;
  ChipInfoPtr info(gpiod_chip_get_info(chip.get()));
  if (!info) {
    *failure = {"gpiod_chip_get_info " + path, errno ? errno : EIO};
    return false;
  }
  out->name = gpiod_chip_info_get_name(info.get());
  out->label = gpiod_chip_info_get_label(info.get());
  out->num_lines = gpiod_chip_info_get_num_lines(info.get());
  out->chip = std::move(chip);
  return true;
}

class GpiodV2LineSource : public GpioLineSource {
 public:
  explicit GpiodV2LineSource(std::string device_dir) : device_dir_(std::move(device_dir)) {}

  bool open(const GpioLineRequest& wiring, std::string* error) override {
    close();
    errno = 0;
    events_.reset(gpiod_edge_event_buffer_new(kEventBufferCapacity));
    if (!events_) {
      *error = "cannot allocate the edge event buffer (gpiod_edge_event_buffer_new: " +
               errnoText(errno ? errno : ENOMEM) + ")";
      return false;
    }
    // Closed when open() returns: a 2.x line request keeps its own fd and outlives its chip.
    OpenChip chip;
    if (!wiring.chip.empty() && !openChipByDescription(wiring.chip, &chip, error)) {
      close();
      return false;
    }
    for (const GpioLineId& ref : wiring.lines) {
      if (!openLine(wiring, ref, chip, error)) {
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
      const gpiod_line_value v =
          gpiod_line_request_get_value(lines_[i].request.get(), lines_[i].offset);
      if (v == GPIOD_LINE_VALUE_ERROR) {
        *error = lines_[i].label + ": cannot read the value (gpiod_line_request_get_value: " +
                 errnoText(errno ? errno : EIO) + ")";
        return false;
      }
      if (v == GPIOD_LINE_VALUE_ACTIVE) out |= 1u << i;
    }
    *levels = out;
    return true;
  }

  bool readEvents(std::vector<EdgeEvent>* events, std::string* error) override {
    for (size_t i = 0; i < lines_.size(); ++i) {
      // Drain what is queued; poll before every read because a read on an empty queue blocks.
      for (;;) {
        const EventFdState state = pollEventFd(lines_[i].fd, lines_[i].label, error);
        if (state == EventFdState::kLost) return false;
        if (state == EventFdState::kEmpty) break;
        errno = 0;
        const int n = gpiod_line_request_read_edge_events(lines_[i].request.get(), events_.get(),
                                                          kEventBufferCapacity);
        if (n < 0) {
          const int err = errno ? errno : EIO;
          *error = eventReadFailedText(lines_[i].label, "gpiod_line_request_read_edge_events", err);
          return false;
        }
        for (int k = 0; k < n; ++k) {
          gpiod_edge_event* e = gpiod_edge_event_buffer_get_event(events_.get(), k);
          // Stamped on CLOCK_MONOTONIC: the request asks for it (the 2.x default), unlike 1.6
          // on kernels before 5.7, so no clock conversion is needed.
          events->push_back({static_cast<unsigned>(i),
                             gpiod_edge_event_get_event_type(e) == GPIOD_EDGE_EVENT_RISING_EDGE,
                             static_cast<int64_t>(gpiod_edge_event_get_timestamp_ns(e))});
        }
        if (n == 0) break;
      }
    }
    return true;
  }

  void close() override {
    lines_.clear();
    events_.reset();
  }

  std::vector<std::string> describeLines() const override {
    std::vector<std::string> out;
    for (const Line& l : lines_) out.push_back(l.label);
    return out;
  }

 private:
  struct Line {
    LineRequestPtr request;
    unsigned offset = 0;
    int fd = -1;
    std::string label;  // `gpiochip0 [pinctrl-bcm2711] line 17 "GPIO17"`
  };

  // The chips' device nodes, in number order (gpiochip2 before gpiochip10), as gpiodetect
  // lists them. Entries that are not GPIO chips are skipped.
  std::vector<std::string> listChipPaths() const {
    std::vector<std::pair<unsigned long, std::string>> found;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(device_dir_, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("gpiochip", 0) != 0) continue;
      const std::string path = entry.path().string();
      if (!gpiod_is_gpiochip_device(path.c_str())) continue;
      const std::string number = name.substr(8);
      found.emplace_back(allDigits(number) ? std::strtoul(number.c_str(), nullptr, 10) : ULONG_MAX,
                         path);
    }
    std::sort(found.begin(), found.end());
    std::vector<std::string> paths;
    for (auto& f : found) paths.push_back(std::move(f.second));
    return paths;
  }

  // A path, a number (3 = gpiochip3), a name (gpiochip3) or a label (pinctrl-bcm2711): what
  // 1.6's gpiod_chip_open_lookup accepted. A label is the first chip carrying it.
  bool openChipByDescription(const std::string& descr, OpenChip* chip, std::string* error) const {
    std::string path;
    if (descr.find('/') != std::string::npos) {
      path = descr;
    } else if (allDigits(descr)) {
      path = device_dir_ + "/gpiochip" + descr;
    } else if (descr.rfind("gpiochip", 0) == 0) {
      path = device_dir_ + "/" + descr;
    }
    Failure failure;
    if (!path.empty()) {
      if (openChipAt(path, chip, &failure)) return true;
      *error = "cannot open GPIO chip '" + descr + "' (" + failure.text() + ")" +
               chipOpenHint(failure.err) + notAChipHint(failure.err);
      return false;
    }
    Failure first_failure;
    for (const std::string& candidate : listChipPaths()) {
      OpenChip c;
      if (!openChipAt(candidate, &c, &failure)) {
        if (first_failure.err == 0) first_failure = failure;
        continue;
      }
      if (c.label == descr) {
        *chip = std::move(c);
        return true;
      }
    }
    if (first_failure.err != 0) {
      // The label may be on the chip that would not open: say why rather than "no such chip".
      *error = "cannot open GPIO chip '" + descr + "' (no chip that opens has that label; " +
               first_failure.text() + ")" + chipOpenHint(first_failure.err);
    } else {
      *error = "cannot open GPIO chip '" + descr + "' (no chip in " + device_dir_ +
               " has that label: " + errnoText(ENOENT) + ")" + chipOpenHint(ENOENT);
    }
    return false;
  }

  static std::string notAChipHint(int err) {
    return err == ENOTTY || err == ENODEV ? ": not a GPIO chip (gpiodetect lists the chips)" : "";
  }

  // Which chip and offset carry the line named `name`, over every chip, as `gpiofind` does.
  bool findLineOnAnyChip(const std::string& name, OpenChip* chip, unsigned* offset,
                         std::string* error) const {
    Failure first_failure;
    Failure failure;
    std::vector<std::string> searched;
    for (const std::string& path : listChipPaths()) {
      OpenChip c;
      if (!openChipAt(path, &c, &failure)) {
        if (first_failure.err == 0) first_failure = failure;
        continue;
      }
      errno = 0;
      const int found = gpiod_chip_get_line_offset_from_name(c.chip.get(), name.c_str());
      if (found >= 0) {
        *chip = std::move(c);
        *offset = static_cast<unsigned>(found);
        return true;
      }
      if (errno != ENOENT && errno != 0 && first_failure.err == 0) {
        first_failure = {"gpiod_chip_get_line_offset_from_name " + c.name, errno};
      }
      searched.push_back(c.name);
    }
    *error = "no GPIO line named \"" + name + "\" on any chip (";
    if (first_failure.err != 0) {
      *error += first_failure.text() + ")" + chipOpenHint(first_failure.err);
    } else if (searched.empty()) {
      *error += "no chip in " + device_dir_ + ": " + errnoText(ENOENT) + ")";
    } else {
      std::string chips;
      for (const std::string& s : searched) chips += (chips.empty() ? "" : ", ") + s;
      *error += "gpiod_chip_get_line_offset_from_name on " + chips + ": " + errnoText(ENOENT) + ")";
    }
    return false;
  }

  bool openLine(const GpioLineRequest& w, const GpioLineId& ref, const OpenChip& wiring_chip,
                std::string* error) {
    OpenChip found_chip;  // for a line by name on any chip
    const OpenChip* chip = &wiring_chip;
    unsigned offset = ref.offset;
    if (!ref.by_name) {
      if (!wiring_chip.chip) {
        *error = "line " + std::to_string(ref.offset) + " is given by offset but no chip is named";
        return false;
      }
    } else if (wiring_chip.chip) {
      errno = 0;
      const int found =
          gpiod_chip_get_line_offset_from_name(wiring_chip.chip.get(), ref.name.c_str());
      if (found < 0) {
        *error = "chip '" + w.chip + "' has no line named \"" + ref.name +
                 "\" (gpiod_chip_get_line_offset_from_name: " + errnoText(errno ? errno : ENOENT) +
                 ")";
        return false;
      }
      offset = static_cast<unsigned>(found);
    } else {
      if (!findLineOnAnyChip(ref.name, &found_chip, &offset, error)) return false;
      chip = &found_chip;
    }

    errno = 0;
    LineInfoPtr info(gpiod_chip_get_line_info(chip->chip.get(), offset));
    if (!info) {
      *error = "chip '" + (w.chip.empty() ? chip->name : w.chip) + "' has no line " +
               std::to_string(offset) + " (it has " + std::to_string(chip->num_lines) +
               " lines; gpiod_chip_get_line_info: " + errnoText(errno ? errno : EINVAL) + ")";
      return false;
    }
    Line l;
    l.offset = offset;
    l.label = chip->name + " [" + chip->label + "] line " + std::to_string(offset);
    const char* name = gpiod_line_info_get_name(info.get());
    if (name != nullptr && *name != '\0') l.label += std::string(" \"") + name + "\"";

    Failure failure;
    l.request = requestLine(*chip, offset, w, &failure);
    if (!l.request) {
      *error = l.label + ": cannot request the line (" + failure.text() + ")" +
               requestHint(failure.err, *chip, offset, w);
      return false;
    }
    l.fd = gpiod_line_request_get_fd(l.request.get());
    if (l.fd < 0) {
      *error = l.label + ": no event fd after the request (gpiod_line_request_get_fd)";
      return false;
    }
    lines_.push_back(std::move(l));
    return true;
  }

  // Input, both edges, monotonic stamps, the wiring's active-low and bias; null with the failing
  // call and its errno in `failure` (taken at once: the frees on the way out may touch errno).
  static LineRequestPtr requestLine(const OpenChip& chip, unsigned offset, const GpioLineRequest& w,
                                    Failure* failure) {
    auto failed = [failure](const char* call, bool ok) {
      if (!ok) *failure = {call, errno ? errno : EIO};
      return !ok;
    };
    errno = 0;
    LineSettingsPtr settings(gpiod_line_settings_new());
    if (failed("gpiod_line_settings_new", settings != nullptr)) return nullptr;
    LineConfigPtr line_config(gpiod_line_config_new());
    if (failed("gpiod_line_config_new", line_config != nullptr)) return nullptr;
    RequestConfigPtr request_config(gpiod_request_config_new());
    if (failed("gpiod_request_config_new", request_config != nullptr)) return nullptr;
    if (failed(
            "gpiod_line_settings_set_direction",
            gpiod_line_settings_set_direction(settings.get(), GPIOD_LINE_DIRECTION_INPUT) == 0) ||
        failed("gpiod_line_settings_set_edge_detection",
               gpiod_line_settings_set_edge_detection(settings.get(), GPIOD_LINE_EDGE_BOTH) == 0) ||
        failed("gpiod_line_settings_set_bias",
               gpiod_line_settings_set_bias(settings.get(), biasOf(w.bias)) == 0) ||
        failed(
            "gpiod_line_settings_set_event_clock",
            gpiod_line_settings_set_event_clock(settings.get(), GPIOD_LINE_CLOCK_MONOTONIC) == 0)) {
      return nullptr;
    }
    gpiod_line_settings_set_active_low(settings.get(), w.active_low);
    if (failed("gpiod_line_config_add_line_settings",
               gpiod_line_config_add_line_settings(line_config.get(), &offset, 1, settings.get()) ==
                   0)) {
      return nullptr;
    }
    gpiod_request_config_set_consumer(request_config.get(), kConsumer);
    errno = 0;
    LineRequestPtr request(
        gpiod_chip_request_lines(chip.chip.get(), request_config.get(), line_config.get()));
    failed("gpiod_chip_request_lines", request != nullptr);
    return request;
  }

  static std::string requestHint(int err, const OpenChip& chip, unsigned offset,
                                 const GpioLineRequest& w) {
    if (err == EBUSY) {
      LineInfoPtr info(gpiod_chip_get_line_info(chip.chip.get(), offset));
      return lineBusyHint(info ? gpiod_line_info_get_consumer(info.get()) : nullptr);
    }
    if (err == EACCES || err == EPERM) return ": permission denied";
    // Kernels before 5.10 have no v2 line requests at all and refuse every one with EINVAL.
    if (err == EINVAL && w.bias != GpioLineBias::kAsIs) {
      return biasRejectedHint() + "; libgpiod 2 also needs Linux 5.10 or later";
    }
    if (err == EINVAL) {
      return ": the kernel rejected the request; libgpiod 2 needs Linux 5.10 or later";
    }
    return "";
  }

  std::string device_dir_;
  std::vector<Line> lines_;
  EdgeEventBufferPtr events_;
};

}  // namespace

std::unique_ptr<GpioLineSource> makeGpiodV2LineSource(const std::string& device_dir) {
  return std::make_unique<GpiodV2LineSource>(device_dir);
}

}  // namespace skin
