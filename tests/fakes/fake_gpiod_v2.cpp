// Implements exactly the gpiod_* functions gpiod_v2_backend.cpp calls, against the signatures in
// the libgpiod 2.x gpiod.h the build found, so a changed call is a compile error here.
#include "fake_gpiod_v2.h"

#include <fcntl.h>
#include <gpiod.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

namespace {

struct FakeLine {
  unsigned offset = 0;
  std::string name;
  int physical = -1;
  int fail_errno = 0;
  int value_errno = 0;
  std::string holder;
  fake_gpiod_v2::Request last;
  gpiod_line_request* live = nullptr;  // the request holding the line now
};

struct FakeChip {
  std::string name;
  std::string label;
  std::vector<FakeLine> lines;
  bool removed = false;
  int open_errno = 0;
};

}  // namespace

struct gpiod_chip {
  FakeChip* chip = nullptr;
};

struct gpiod_chip_info {
  std::string name;
  std::string label;
  size_t num_lines = 0;
};

struct gpiod_line_info {
  std::string name;
  std::string consumer;
};

struct gpiod_line_settings {
  gpiod_line_direction direction = GPIOD_LINE_DIRECTION_AS_IS;
  gpiod_line_edge edge = GPIOD_LINE_EDGE_NONE;
  gpiod_line_bias bias = GPIOD_LINE_BIAS_AS_IS;
  bool active_low = false;
  gpiod_line_clock clock = GPIOD_LINE_CLOCK_MONOTONIC;
};

struct gpiod_line_config {
  std::vector<std::pair<unsigned, gpiod_line_settings>> lines;
};

struct gpiod_request_config {
  std::string consumer;
};

struct gpiod_edge_event {
  gpiod_edge_event_type type = GPIOD_EDGE_EVENT_RISING_EDGE;
  uint64_t timestamp_ns = 0;
  unsigned offset = 0;
};

struct gpiod_edge_event_buffer {
  size_t capacity = 0;
  std::vector<gpiod_edge_event> events;
};

struct gpiod_line_request {
  FakeChip* chip = nullptr;
  std::vector<std::pair<unsigned, gpiod_line_settings>> lines;
  std::string consumer;
  int pipe_read = -1;
  int pipe_write = -1;
  std::deque<gpiod_edge_event> events;
};

namespace {

struct State {
  std::string dev_dir;
  std::map<std::string, std::unique_ptr<FakeChip>> chips;
  int open_chips = 0;
  int live_requests = 0;
  int live_objects = 0;
  int reads_that_would_block = 0;
};

State& state() {
  static State s;
  return s;
}

FakeChip* chipByName(const std::string& name) {
  auto it = state().chips.find(name);
  return it == state().chips.end() ? nullptr : it->second.get();
}

FakeLine* lineOf(const std::string& chip, unsigned offset) {
  FakeChip* c = chipByName(chip);
  return c != nullptr && offset < c->lines.size() ? &c->lines[offset] : nullptr;
}

// The chip a path names, if it is one of the fake's device files.
FakeChip* chipAtPath(const char* path) {
  const std::filesystem::path p(path);
  if (p.parent_path() != std::filesystem::path(state().dev_dir)) return nullptr;
  FakeChip* c = chipByName(p.filename().string());
  return c != nullptr && !c->removed ? c : nullptr;
}

const gpiod_line_settings* settingsIn(const gpiod_line_request* r, unsigned offset) {
  for (const auto& [o, s] : r->lines) {
    if (o == offset) return &s;
  }
  return nullptr;
}

int physicalLevel(const FakeLine& l) {
  if (l.physical >= 0) return l.physical;
  // An open switch contact: the pull decides, and without one the input floats (reads 0 here).
  if (l.live != nullptr && settingsIn(l.live, l.offset)->bias == GPIOD_LINE_BIAS_PULL_UP) return 1;
  return 0;
}

void closePipe(int* fd) {
  if (*fd >= 0) ::close(*fd);
  *fd = -1;
}

// What a request's fd does once the chip is gone, by `how`.
void breakRequestFd(fake_gpiod_v2::Removal how, int* read_fd, int* write_fd) {
  using fake_gpiod_v2::Removal;
  switch (how) {
    case Removal::kHangUp:  // no writer left: the read end reports POLLHUP
      break;
    case Removal::kPollError: {
      // The fd number now holds the write end of a pipe without a reader: POLLERR.
      int orphan[2];
      if (::pipe2(orphan, O_CLOEXEC) != 0) std::abort();
      ::close(orphan[0]);
      ::dup2(orphan[1], *read_fd);
      ::close(orphan[1]);
      break;
    }
    case Removal::kFdClosed:  // the number is no fd any more: POLLNVAL
      ::close(*read_fd);
      *read_fd = -1;
      break;
    case Removal::kReadFails: {  // poll says an edge is queued; the read finds the chip gone
      const char byte = 1;
      (void)!::write(*write_fd, &byte, 1);
      return;  // the writer stays, so the read end reports only POLLIN
    }
  }
  closePipe(write_fd);
}

template <typename T>
T* counted(T* object) {
  ++state().live_objects;
  return object;
}

template <typename T>
void freeCounted(T* object) {
  if (object == nullptr) return;
  --state().live_objects;
  delete object;
}

}  // namespace

namespace fake_gpiod_v2 {

void reset() {
  State& s = state();
  if (!s.dev_dir.empty()) std::filesystem::remove_all(s.dev_dir);
  s = State{};
  std::string pattern = (std::filesystem::temp_directory_path() / "fake_gpiod_v2_XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) std::abort();
  s.dev_dir = pattern;
}

const std::string& devDir() {
  return state().dev_dir;
}

void addChip(const std::string& name, const std::string& label, unsigned num_lines) {
  auto chip = std::make_unique<FakeChip>();
  chip->name = name;
  chip->label = label;
  chip->lines.resize(num_lines);
  for (unsigned i = 0; i < num_lines; ++i) chip->lines[i].offset = i;
  state().chips[name] = std::move(chip);
  std::ofstream(state().dev_dir + "/" + name).put('\n');
}

void setLineName(const std::string& chip, unsigned offset, const std::string& line_name) {
  lineOf(chip, offset)->name = line_name;
}

void setPhysical(const std::string& chip, unsigned offset, int level) {
  lineOf(chip, offset)->physical = level;
}

void failOpen(const std::string& chip, int err) {
  chipByName(chip)->open_errno = err;
}

void failRequest(const std::string& chip, unsigned offset, int err, const std::string& holder) {
  FakeLine* l = lineOf(chip, offset);
  l->fail_errno = err;
  l->holder = holder;
}

void pushEdge(const std::string& chip, unsigned offset, int level, int64_t timestamp_ns) {
  FakeLine* l = lineOf(chip, offset);
  const int before = physicalLevel(*l);
  l->physical = level;
  if (l->live == nullptr || before == level || l->live->pipe_write < 0) return;
  const gpiod_line_settings* s = settingsIn(l->live, offset);
  if (s->edge == GPIOD_LINE_EDGE_NONE) return;
  const int logical = level ^ (s->active_low ? 1 : 0);
  if ((s->edge == GPIOD_LINE_EDGE_RISING && !logical) ||
      (s->edge == GPIOD_LINE_EDGE_FALLING && logical)) {
    return;
  }
  gpiod_edge_event e;
  e.type = logical ? GPIOD_EDGE_EVENT_RISING_EDGE : GPIOD_EDGE_EVENT_FALLING_EDGE;
  e.timestamp_ns = static_cast<uint64_t>(timestamp_ns);
  e.offset = offset;
  l->live->events.push_back(e);
  const char byte = 1;
  (void)!::write(l->live->pipe_write, &byte, 1);
}

void removeChip(const std::string& chip, Removal how) {
  FakeChip* c = chipByName(chip);
  c->removed = true;
  std::filesystem::remove(state().dev_dir + "/" + chip);
  for (FakeLine& l : c->lines) {
    if (l.live != nullptr && l.live->pipe_read >= 0) {
      breakRequestFd(how, &l.live->pipe_read, &l.live->pipe_write);
    }
  }
}

void restoreChip(const std::string& chip) {
  chipByName(chip)->removed = false;
  std::ofstream(state().dev_dir + "/" + chip).put('\n');
}

void failValueRead(const std::string& chip, unsigned offset, int err) {
  lineOf(chip, offset)->value_errno = err;
}

Request lastRequest(const std::string& chip, unsigned offset) {
  return lineOf(chip, offset)->last;
}

int openChips() {
  return state().open_chips;
}
int liveRequests() {
  return state().live_requests;
}
int liveObjects() {
  return state().live_objects;
}
int readsThatWouldBlock() {
  return state().reads_that_would_block;
}

}  // namespace fake_gpiod_v2

extern "C" {

bool gpiod_is_gpiochip_device(const char* path) {
  return chipAtPath(path) != nullptr;
}

struct gpiod_chip* gpiod_chip_open(const char* path) {
  FakeChip* c = chipAtPath(path);
  if (c == nullptr) {
    errno = ENOENT;
    return nullptr;
  }
  if (c->open_errno != 0) {
    errno = c->open_errno;
    return nullptr;
  }
  ++state().open_chips;
  return new gpiod_chip{c};
}

void gpiod_chip_close(struct gpiod_chip* chip) {
  if (chip == nullptr) return;
  --state().open_chips;
  delete chip;
}

struct gpiod_chip_info* gpiod_chip_get_info(struct gpiod_chip* chip) {
  if (chip->chip->removed) {
    errno = ENODEV;
    return nullptr;
  }
  return counted(
      new gpiod_chip_info{chip->chip->name, chip->chip->label, chip->chip->lines.size()});
}

void gpiod_chip_info_free(struct gpiod_chip_info* info) {
  freeCounted(info);
}
const char* gpiod_chip_info_get_name(struct gpiod_chip_info* info) {
  return info->name.c_str();
}
const char* gpiod_chip_info_get_label(struct gpiod_chip_info* info) {
  return info->label.c_str();
}
size_t gpiod_chip_info_get_num_lines(struct gpiod_chip_info* info) {
  return info->num_lines;
}

struct gpiod_line_info* gpiod_chip_get_line_info(struct gpiod_chip* chip, unsigned int offset) {
  if (chip->chip->removed) {
    errno = ENODEV;
    return nullptr;
  }
  if (offset >= chip->chip->lines.size()) {
    errno = EINVAL;
    return nullptr;
  }
  const FakeLine& l = chip->chip->lines[offset];
  return counted(new gpiod_line_info{l.name, l.live != nullptr ? l.live->consumer : l.holder});
}

void gpiod_line_info_free(struct gpiod_line_info* info) {
  freeCounted(info);
}
const char* gpiod_line_info_get_name(struct gpiod_line_info* info) {
  return info->name.empty() ? nullptr : info->name.c_str();
}
const char* gpiod_line_info_get_consumer(struct gpiod_line_info* info) {
  return info->consumer.empty() ? nullptr : info->consumer.c_str();
}

int gpiod_chip_get_line_offset_from_name(struct gpiod_chip* chip, const char* name) {
  if (chip->chip->removed) {
    errno = ENODEV;
    return -1;
  }
  for (const FakeLine& l : chip->chip->lines) {
    if (l.name == name) return static_cast<int>(l.offset);
  }
  errno = ENOENT;
  return -1;
}

struct gpiod_line_settings* gpiod_line_settings_new(void) {
  return counted(new gpiod_line_settings);
}
void gpiod_line_settings_free(struct gpiod_line_settings* settings) {
  freeCounted(settings);
}
int gpiod_line_settings_set_direction(struct gpiod_line_settings* settings,
                                      enum gpiod_line_direction direction) {
  settings->direction = direction;
  return 0;
}
int gpiod_line_settings_set_edge_detection(struct gpiod_line_settings* settings,
                                           enum gpiod_line_edge edge) {
  settings->edge = edge;
  return 0;
}
int gpiod_line_settings_set_bias(struct gpiod_line_settings* settings, enum gpiod_line_bias bias) {
  settings->bias = bias;
  return 0;
}
void gpiod_line_settings_set_active_low(struct gpiod_line_settings* settings, bool active_low) {
  settings->active_low = active_low;
}
int gpiod_line_settings_set_event_clock(struct gpiod_line_settings* settings,
                                        enum gpiod_line_clock event_clock) {
  settings->clock = event_clock;
  return 0;
}

struct gpiod_line_config* gpiod_line_config_new(void) {
  return counted(new gpiod_line_config);
}
void gpiod_line_config_free(struct gpiod_line_config* config) {
  freeCounted(config);
}
int gpiod_line_config_add_line_settings(struct gpiod_line_config* config,
                                        const unsigned int* offsets, size_t num_offsets,
                                        struct gpiod_line_settings* settings) {
  for (size_t i = 0; i < num_offsets; ++i) {
    config->lines.emplace_back(offsets[i], settings ? *settings : gpiod_line_settings{});
  }
  return 0;
}

struct gpiod_request_config* gpiod_request_config_new(void) {
  return counted(new gpiod_request_config);
}
void gpiod_request_config_free(struct gpiod_request_config* config) {
  freeCounted(config);
}
void gpiod_request_config_set_consumer(struct gpiod_request_config* config, const char* consumer) {
  config->consumer = consumer ? consumer : "";
}

struct gpiod_line_request* gpiod_chip_request_lines(struct gpiod_chip* chip,
                                                    struct gpiod_request_config* req_cfg,
                                                    struct gpiod_line_config* line_cfg) {
  FakeChip* c = chip->chip;
  if (line_cfg == nullptr || line_cfg->lines.empty()) {
    errno = EINVAL;
    return nullptr;
  }
  if (c->removed) {
    errno = ENODEV;
    return nullptr;
  }
  for (const auto& [offset, s] : line_cfg->lines) {
    // The kernel refuses edge detection on a line that is not an input.
    if (offset >= c->lines.size() ||
        (s.edge != GPIOD_LINE_EDGE_NONE && s.direction != GPIOD_LINE_DIRECTION_INPUT)) {
      errno = EINVAL;
      return nullptr;
    }
    if (c->lines[offset].fail_errno != 0) {
      errno = c->lines[offset].fail_errno;
      return nullptr;
    }
    if (c->lines[offset].live != nullptr) {
      errno = EBUSY;
      return nullptr;
    }
  }
  auto r = std::make_unique<gpiod_line_request>();
  r->chip = c;
  r->lines = line_cfg->lines;
  r->consumer = req_cfg != nullptr ? req_cfg->consumer : "";
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) return nullptr;
  r->pipe_read = fds[0];
  r->pipe_write = fds[1];
  fake_gpiod_v2::Request record;
  record.requested = true;
  record.consumer = r->consumer;
  for (const auto& entry : r->lines) record.offsets.push_back(entry.first);
  for (const auto& [offset, s] : r->lines) {
    FakeLine& l = c->lines[offset];
    l.live = r.get();
    l.last = record;
    l.last.direction = s.direction;
    l.last.edge_detection = s.edge;
    l.last.bias = s.bias;
    l.last.active_low = s.active_low;
    l.last.event_clock = s.clock;
  }
  ++state().live_requests;
  return r.release();
}

void gpiod_line_request_release(struct gpiod_line_request* request) {
  if (request == nullptr) return;
  for (const auto& entry : request->lines) {
    FakeLine& l = request->chip->lines[entry.first];
    l.live = nullptr;
    l.last.requested = false;  // the settings stay readable through lastRequest()
  }
  closePipe(&request->pipe_read);
  closePipe(&request->pipe_write);
  --state().live_requests;
  delete request;
}

int gpiod_line_request_get_fd(struct gpiod_line_request* request) {
  return request->pipe_read;
}

enum gpiod_line_value gpiod_line_request_get_value(struct gpiod_line_request* request,
                                                   unsigned int offset) {
  if (request->chip->removed) {
    errno = ENODEV;
    return GPIOD_LINE_VALUE_ERROR;
  }
  const gpiod_line_settings* s = settingsIn(request, offset);
  if (s == nullptr) {
    errno = EINVAL;
    return GPIOD_LINE_VALUE_ERROR;
  }
  if (request->chip->lines[offset].value_errno != 0) {
    errno = request->chip->lines[offset].value_errno;
    return GPIOD_LINE_VALUE_ERROR;
  }
  const int logical = physicalLevel(request->chip->lines[offset]) ^ (s->active_low ? 1 : 0);
  return logical ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE;
}

int gpiod_line_request_read_edge_events(struct gpiod_line_request* request,
                                        struct gpiod_edge_event_buffer* buffer, size_t max_events) {
  if (request->chip->removed) {
    errno = ENODEV;
    return -1;
  }
  if (request->events.empty()) ++state().reads_that_would_block;
  buffer->events.clear();
  const size_t n = std::min({max_events, buffer->capacity, request->events.size()});
  for (size_t i = 0; i < n; ++i) {
    buffer->events.push_back(request->events.front());
    request->events.pop_front();
    char byte;
    (void)!::read(request->pipe_read, &byte, 1);
  }
  return static_cast<int>(n);
}

struct gpiod_edge_event_buffer* gpiod_edge_event_buffer_new(size_t capacity) {
  auto* buffer = counted(new gpiod_edge_event_buffer);
  buffer->capacity = capacity == 0 ? 64 : capacity;
  return buffer;
}
void gpiod_edge_event_buffer_free(struct gpiod_edge_event_buffer* buffer) {
  freeCounted(buffer);
}
struct gpiod_edge_event* gpiod_edge_event_buffer_get_event(struct gpiod_edge_event_buffer* buffer,
                                                           unsigned long index) {
  return index < buffer->events.size() ? &buffer->events[index] : nullptr;
}

enum gpiod_edge_event_type gpiod_edge_event_get_event_type(struct gpiod_edge_event* event) {
  return event->type;
}
uint64_t gpiod_edge_event_get_timestamp_ns(struct gpiod_edge_event* event) {
  return event->timestamp_ns;
}

}  // extern "C"
