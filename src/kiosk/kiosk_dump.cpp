#include "kiosk/kiosk_dump.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

#include "base/image_io.hpp"

namespace skin {

bool writePngAtomically(const std::string& path, int width, int height,
                        const std::vector<std::uint8_t>& rgba, std::string* error) {
  // Encoded in memory, so that a full disk shows up as a failed write() of the atomic write.
  const std::vector<std::uint8_t> png = encodePng(width, height, 4, rgba);
  if (png.empty()) {
    *error = path + ": PNG encoding failed (out of memory)";
    return false;
  }
  const AtomicWriteResult written = writeBytesAtomically(path, png.data(), png.size());
  if (!written.ok()) *error = written.message(path);
  return written.ok();
}

FrameDumper::FrameDumper(std::string dir, int keep, WriteCall write_call)
    : dir_(std::move(dir)), keep_(keep), write_call_(std::move(write_call)) {}

std::string FrameDumper::fileName(std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame-%08lld.png", static_cast<long long>(frame));
  return name;
}

bool FrameDumper::evictOldest() {
  if (kept_.size() < 2) return false;
  ::unlink(kept_.front().c_str());
  kept_.pop_front();
  ++evicted_;
  return true;
}

std::string FrameDumper::dump(std::int64_t frame, int width, int height,
                              const std::vector<std::uint8_t>& rgba) {
  const std::string path = dir_ + "/" + fileName(frame);
  std::string error;
  std::string eviction_warning;
  const std::vector<std::uint8_t> png = encodePng(width, height, 4, rgba);
  if (png.empty()) {
    error = path + ": PNG encoding failed (out of memory)";
  } else {
    AtomicWriteOptions options;
    options.write_call = write_call_;
    // Two tries at most: a failed write frees the oldest dump and tries once more, so one frame
    // costs at most two writes and one removal however full the disk is.
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (room_needed_ && evictOldest() && !eviction_warned_) {
        eviction_warned_ = true;
        eviction_warning = "--dump-every " + dir_ +
                           ": a write failed; removing this run's oldest dumps to make room, so "
                           "fewer than --keep " +
                           std::to_string(keep_) + " stay (warned once)";
      }
      const AtomicWriteResult written = writeBytesAtomically(path, png.data(), png.size(), options);
      if (written.ok()) {
        error.clear();
        room_needed_ = false;
        break;
      }
      error = written.message(path);
      // Room helps only when the bytes could not be written: not for a folder that is gone.
      room_needed_ = written.failedWritingBytes();
      if (!room_needed_ || kept_.size() < 2) break;
    }
  }
  if (!error.empty()) {
    ++failed_;
    if (failing_) return eviction_warning;
    failing_ = true;
    return (eviction_warning.empty() ? "" : eviction_warning + "; ") + "--dump-every " + dir_ +
           ": " + error +
           "; frames are not dumped until it is writable again, rendering goes on (warned once)";
  }
  failing_ = false;
  ++written_;
  kept_.push_back(path);
  // Older frames go only after a newer one is complete, so K whole frames are always there.
  while (keep_ > 0 && kept_.size() > static_cast<std::size_t>(keep_)) {
    ::unlink(kept_.front().c_str());
    kept_.pop_front();
  }
  return eviction_warning;
}

}  // namespace skin
