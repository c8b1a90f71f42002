// A scripted stand-in for the libgpiod 2.x calls that platform/gpio/gpiod_v2_backend.cpp makes.
// Tests describe chips and lines, script values, edges and errno, then check what the backend
// requested. Each chip is also an (empty) file gpiochipN in devDir(), because 2.x opens chips by
// path and the backend lists that folder to find a chip by number or label or a line by name.
// Like the kernel, the fake applies a request's active-low to values and edge types, and its
// bias decides what an unconnected (floating) line reads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fake_gpiod_v2 {

// Forgets every chip and request and makes a fresh, empty devDir().
void reset();
// The folder holding the chips' device files; pass it to makeGpiodV2LineSource().
const std::string& devDir();
// A chip devDir()/<name> with `num_lines` unnamed lines.
void addChip(const std::string& name, const std::string& label, unsigned num_lines);
void setLineName(const std::string& chip, unsigned offset, const std::string& line_name);
// The physical level on the pin (what a meter would read); -1 = floating (bias decides).
void setPhysical(const std::string& chip, unsigned offset, int level);
// gpiod_chip_open(devDir()/<chip>) fails with this errno (EACCES, ...).
void failOpen(const std::string& chip, int err);
// gpiod_chip_request_lines for this line fails with `err`; for EBUSY, `holder` is the consumer
// that gpiod_line_info_get_consumer reports.
void failRequest(const std::string& chip, unsigned offset, int err, const std::string& holder = "");
// The pin changes to `level` at `timestamp_ns`: queues an edge event when the line is
// requested with edge detection (as the kernel does) and changes what get_value returns.
void pushEdge(const std::string& chip, unsigned offset, int level, int64_t timestamp_ns);
// How the chip's device goes away, as the backend sees it on its next poll and read.
enum class Removal {
  kHangUp,     // request fds hang up (POLLHUP), reads fail with ENODEV
  kPollError,  // request fds report POLLERR
  kFdClosed,   // request fds are closed under the backend: POLLNVAL
  kReadFails,  // an edge is queued (POLLIN) but the read fails with ENODEV
};
// The chip's device goes away: its file disappears; opens, requests and value reads fail
// until restoreChip().
void removeChip(const std::string& chip, Removal how = Removal::kHangUp);
// The chip comes back (re-plugged, driver reloaded): its file is there again and it opens.
void restoreChip(const std::string& chip);
// gpiod_line_request_get_value on this line fails with `err` (0: reads again).
void failValueRead(const std::string& chip, unsigned offset, int err);

// What the line settings of the last request of a line said, in the header's enum values.
struct Request {
  bool requested = false;  // false again once released
  std::string consumer;
  int direction = 0;
  int edge_detection = 0;
  int bias = 0;
  bool active_low = false;
  int event_clock = 0;
  std::vector<unsigned> offsets;  // of the whole request
};
Request lastRequest(const std::string& chip, unsigned offset);

int openChips();            // gpiod_chip_open without gpiod_chip_close
int liveRequests();         // gpiod_chip_request_lines without gpiod_line_request_release
int liveObjects();          // infos, settings, configs and event buffers not yet freed
int readsThatWouldBlock();  // read_edge_events with nothing queued: the real one would block

}  // namespace fake_gpiod_v2
