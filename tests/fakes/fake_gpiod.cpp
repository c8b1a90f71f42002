// Implements exactly the gpiod_* functions gpiod_v1_backend.cpp calls, against the signatures in
// Debian's /usr/include/gpiod.h (libgpiod 1.6), so a changed call is a compile error here.
#include "fake_gpiod.h"

#include <fcntl.h>
#include <gpiod.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <deque>
#include <map>
#include <memory>
#include <vector>

struct gpiod_line {
  gpiod_chip* chip = nullptr;
  unsigned offset = 0;
  std::string name;
  int physical = -1;
  int fail_errno = 0;
  int value_errno = 0;
  std::string holder;
  fake_gpiod::Request request;
  int pipe_read = -1;
  int pipe_write = -1;
  std::deque<gpiod_line_event> events;
};

struct gpiod_chip {
  std::string name;
  std::string label;
  std::vector<std::unique_ptr<gpiod_line>> lines;
  bool removed = false;
  int open_count = 0;  // handles: the fake hands out one object per chip, counted
};

namespace {

struct State {
  std::map<std::string, std::unique_ptr<gpiod_chip>> chips;
  std::map<std::string, int> open_failures;
  int open_chips = 0;
  int requested_lines = 0;
};

State& state() {
  static State s;
  return s;
}

gpiod_chip* chipByName(const std::string& name) {
  auto it = state().chips.find(name);
  return it == state().chips.end() ? nullptr : it->second.get();
}

gpiod_line* lineOf(const std::string& chip, unsigned offset) {
  gpiod_chip* c = chipByName(chip);
  return c != nullptr && offset < c->lines.size() ? c->lines[offset].get() : nullptr;
}

bool activeLow(const gpiod_line* l) {
  return l->request.requested && (l->request.flags & GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW);
}

int physicalLevel(const gpiod_line* l) {
  if (l->physical >= 0) return l->physical;
  // An open switch contact: the pull decides, and without one the input floats (reads 0 here).
  if (l->request.flags & GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP) return 1;
  return 0;
}

void closePipe(gpiod_line* l) {
  if (l->pipe_read >= 0) ::close(l->pipe_read);
  if (l->pipe_write >= 0) ::close(l->pipe_write);
  l->pipe_read = l->pipe_write = -1;
}

gpiod_line* lineByFd(int fd) {
  for (auto& [name, chip] : state().chips) {
    for (auto& l : chip->lines) {
      if (l->pipe_read == fd) return l.get();
    }
  }
  return nullptr;
}

// What the backend's event fd does once the chip is gone, by `how`.
void breakEventFd(fake_gpiod::Removal how, int* read_fd, int* write_fd) {
  using fake_gpiod::Removal;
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
  if (*write_fd >= 0) ::close(*write_fd);
  *write_fd = -1;
}

gpiod_chip* openChip(gpiod_chip* c) {
  ++c->open_count;
  ++state().open_chips;
  return c;
}

}  // namespace

namespace fake_gpiod {

void reset() {
  for (auto& [name, chip] : state().chips) {
    for (auto& l : chip->lines) closePipe(l.get());
  }
  state() = State{};
}

void addChip(const std::string& name, const std::string& label, unsigned num_lines) {
  auto chip = std::make_unique<gpiod_chip>();
  chip->name = name;
  chip->label = label;
  for (unsigned i = 0; i < num_lines; ++i) {
    auto l = std::make_unique<gpiod_line>();
    l->chip = chip.get();
    l->offset = i;
    chip->lines.push_back(std::move(l));
  }
  state().chips[name] = std::move(chip);
}

void setLineName(const std::string& chip, unsigned offset, const std::string& line_name) {
  lineOf(chip, offset)->name = line_name;
}

void setPhysical(const std::string& chip, unsigned offset, int level) {
  lineOf(chip, offset)->physical = level;
}

void failOpen(const std::string& descr, int err) {
  state().open_failures[descr] = err;
}

void failRequest(const std::string& chip, unsigned offset, int err, const std::string& holder) {
  gpiod_line* l = lineOf(chip, offset);
  l->fail_errno = err;
  l->holder = holder;
}

void pushEdge(const std::string& chip, unsigned offset, int level, int64_t timestamp_ns) {
  gpiod_line* l = lineOf(chip, offset);
  const int before = physicalLevel(l);
  l->physical = level;
  if (!l->request.requested || l->pipe_write < 0 || before == level) return;
  gpiod_line_event e{};
  e.ts.tv_sec = static_cast<time_t>(timestamp_ns / 1000000000);
  e.ts.tv_nsec = static_cast<long>(timestamp_ns % 1000000000);
  const int logical = level ^ (activeLow(l) ? 1 : 0);
  e.event_type = logical ? GPIOD_LINE_EVENT_RISING_EDGE : GPIOD_LINE_EVENT_FALLING_EDGE;
  l->events.push_back(e);
  const char byte = 1;
  (void)!::write(l->pipe_write, &byte, 1);
}

void removeChip(const std::string& chip, Removal how) {
  gpiod_chip* c = chipByName(chip);
  c->removed = true;
  for (auto& l : c->lines) {
    if (l->pipe_read < 0) continue;
    breakEventFd(how, &l->pipe_read, &l->pipe_write);
  }
}

void restoreChip(const std::string& chip) {
  chipByName(chip)->removed = false;
}

void failValueRead(const std::string& chip, unsigned offset, int err) {
  lineOf(chip, offset)->value_errno = err;
}

Request lastRequest(const std::string& chip, unsigned offset) {
  return lineOf(chip, offset)->request;
}

int openChips() {
  return state().open_chips;
}
int requestedLines() {
  return state().requested_lines;
}

}  // namespace fake_gpiod

extern "C" {

struct gpiod_chip* gpiod_chip_open_lookup(const char* descr) {
  const std::string d = descr;
  auto failure = state().open_failures.find(d);
  if (failure != state().open_failures.end()) {
    errno = failure->second;
    return nullptr;
  }
  for (auto& [name, chip] : state().chips) {
    if (chip->removed) continue;
    if (d == name || d == "/dev/" + name || d == chip->label ||
        (name.rfind("gpiochip", 0) == 0 && d == name.substr(8))) {
      return openChip(chip.get());
    }
  }
  errno = ENOENT;
  return nullptr;
}

void gpiod_chip_close(struct gpiod_chip* chip) {
  for (auto& l : chip->lines) {
    if (l->request.requested) gpiod_line_release(l.get());
  }
  --chip->open_count;
  --state().open_chips;
}

const char* gpiod_chip_name(struct gpiod_chip* chip) {
  return chip->name.c_str();
}
const char* gpiod_chip_label(struct gpiod_chip* chip) {
  return chip->label.c_str();
}
unsigned int gpiod_chip_num_lines(struct gpiod_chip* chip) {
  return static_cast<unsigned>(chip->lines.size());
}

struct gpiod_line* gpiod_chip_get_line(struct gpiod_chip* chip, unsigned int offset) {
  if (offset >= chip->lines.size()) {
    errno = EINVAL;
    return nullptr;
  }
  return chip->lines[offset].get();
}

struct gpiod_line* gpiod_chip_find_line(struct gpiod_chip* chip, const char* name) {
  for (auto& l : chip->lines) {
    if (l->name == name) return l.get();
  }
  errno = ENOENT;
  return nullptr;
}

struct gpiod_line* gpiod_line_find(const char* name) {
  for (auto& [chip_name, chip] : state().chips) {
    if (chip->removed) continue;
    for (auto& l : chip->lines) {
      if (l->name == name) {
        openChip(chip.get());
        return l.get();
      }
    }
  }
  errno = ENOENT;
  return nullptr;
}

struct gpiod_chip* gpiod_line_get_chip(struct gpiod_line* line) {
  return line->chip;
}
void gpiod_line_close_chip(struct gpiod_line* line) {
  gpiod_chip_close(line->chip);
}
unsigned int gpiod_line_offset(struct gpiod_line* line) {
  return line->offset;
}
const char* gpiod_line_name(struct gpiod_line* line) {
  return line->name.empty() ? nullptr : line->name.c_str();
}
const char* gpiod_line_consumer(struct gpiod_line* line) {
  if (line->request.requested) return line->request.consumer.c_str();
  return line->holder.empty() ? nullptr : line->holder.c_str();
}

int gpiod_line_request(struct gpiod_line* line, const struct gpiod_line_request_config* config,
                       int /*default_val*/) {
  if (line->chip->removed) {
    errno = ENODEV;
    return -1;
  }
  if (line->fail_errno != 0) {
    errno = line->fail_errno;
    return -1;
  }
  if (line->request.requested) {
    errno = EBUSY;
    return -1;
  }
  line->request = {true, config->consumer ? config->consumer : "", config->request_type,
                   config->flags};
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) return -1;
  line->pipe_read = fds[0];
  line->pipe_write = fds[1];
  line->events.clear();
  ++state().requested_lines;
  return 0;
}

void gpiod_line_release(struct gpiod_line* line) {
  if (!line->request.requested) return;
  closePipe(line);
  line->events.clear();
  line->request.requested = false;  // flags stay readable through lastRequest()
  --state().requested_lines;
}

int gpiod_line_get_value(struct gpiod_line* line) {
  if (line->chip->removed) {
    errno = ENODEV;
    return -1;
  }
  if (!line->request.requested) {
    errno = EPERM;
    return -1;
  }
  if (line->value_errno != 0) {
    errno = line->value_errno;
    return -1;
  }
  return physicalLevel(line) ^ (activeLow(line) ? 1 : 0);
}

int gpiod_line_event_get_fd(struct gpiod_line* line) {
  if (!line->request.requested) {
    errno = EPERM;
    return -1;
  }
  return line->pipe_read;
}

int gpiod_line_event_read_fd_multiple(int fd, struct gpiod_line_event* events,
                                      unsigned int num_events) {
  gpiod_line* line = lineByFd(fd);
  if (line == nullptr) {
    errno = EBADF;
    return -1;
  }
  if (line->chip->removed) {
    errno = ENODEV;
    return -1;
  }
  unsigned n = 0;
  while (n < num_events && !line->events.empty()) {
    events[n++] = line->events.front();
    line->events.pop_front();
    char byte;
    (void)!::read(fd, &byte, 1);
  }
  return static_cast<int>(n);
}

}  // extern "C"
