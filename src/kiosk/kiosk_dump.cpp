#include "kiosk/kiosk_dump.hpp"

#include <cstdio>
#include <string>

#include "base/atomic_file.hpp"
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
  const AtomicWriteResult written =
      writeBytesAtomically(path, png.data(), png.size(), path + ".tmp");
  if (!written.ok()) *error = written.message(path);
  return written.ok();
}

FrameDumper::FrameDumper(std::string dir, int keep) : dir_(std::move(dir)), keep_(keep) {}

std::string FrameDumper::fileName(std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame-%08lld.png", static_cast<long long>(frame));
  return name;
}

std::string FrameDumper::dump(std::int64_t frame, int width, int height,
                              const std::vector<std::uint8_t>& rgba) {
  const std::string path = dir_ + "/" + fileName(frame);
  std::string error;
  if (!writePngAtomically(path, width, height, rgba, &error)) {
    ++failed_;
    if (failing_) return "";
    failing_ = true;
    return "--dump-every " + dir_ + ": " + error +
           "; frames are not dumped until it is writable again, rendering goes on (warned "
           "once)";
  }
  if (failing_) {
    failing_ = false;
  }
  ++written_;
  kept_.push_back(path);
  // Older frames go only after a newer one is complete, so K whole frames are always there.
  while (keep_ > 0 && kept_.size() > static_cast<std::size_t>(keep_)) {
    std::remove(kept_.front().c_str());
    kept_.pop_front();
  }
  return "";
}

}  // namespace skin
