// A scripted stand-in for the libgpiod 1.6 calls that platform/gpio/gpiod_v1_backend.cpp makes.
// Tests describe chips and lines, script values, edges and errno, then check what the backend
// requested. Like the kernel, the fake applies the request's active-low flag to values and edge
// types, and its bias flags decide what an unconnected (floating) line reads.
#pragma once

#include <cstdint>
#include <string>

namespace fake_gpiod {

void reset();
// A chip /dev/<name> with `num_lines` unnamed lines.
void addChip(const std::string& name, const std::string& label, unsigned num_lines);
void setLineName(const std::string& chip, unsigned offset, const std::string& line_name);
// The physical level on the pin (what a meter would read); -1 = floating (bias decides).
void setPhysical(const std::string& chip, unsigned offset, int level);
// gpiod_chip_open_lookup(descr) fails with this errno (EACCES, ...).
void failOpen(const std::string& descr, int err);
// gpiod_line_request on this line fails with `err`; for EBUSY, `holder` is the consumer.
void failRequest(const std::string& chip, unsigned offset, int err, const std::string& holder = "");
// The pin changes to `level` at `timestamp_ns`: queues an edge event when the line is
// requested for events (as the kernel does) and changes what gpiod_line_get_value returns.
void pushEdge(const std::string& chip, unsigned offset, int level, int64_t timestamp_ns);
// How the chip's device goes away, as the backend sees it on its next poll and read.
enum class Removal {
  kHangUp,     // event fds hang up (POLLHUP), reads fail with ENODEV
  kPollError,  // event fds report POLLERR
  kFdClosed,   // event fds are closed under the backend: POLLNVAL, reads fail with EBADF
  kReadFails,  // an edge is queued (POLLIN) but the read fails with ENODEV
};
// The chip's device goes away; opens, requests and value reads fail with ENODEV until
// restoreChip().
void removeChip(const std::string& chip, Removal how = Removal::kHangUp);
// The chip comes back (re-plugged, driver reloaded): it opens and its lines can be requested.
void restoreChip(const std::string& chip);
// gpiod_line_get_value on this line fails with `err` (0: reads again).
void failValueRead(const std::string& chip, unsigned offset, int err);

struct Request {
  bool requested = false;
  std::string consumer;
  int request_type = 0;
  int flags = 0;
};
Request lastRequest(const std::string& chip, unsigned offset);
int openChips();       // chips opened and not yet closed
int requestedLines();  // lines requested and not yet released

}  // namespace fake_gpiod
