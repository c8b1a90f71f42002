#include "kiosk/kiosk_dump.hpp"

// A private, static copy of stb_image_write (as render/image_io.cpp keeps one): the kiosk needs
// the in-memory encoder so that a full disk shows up as a failed write().
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "kiosk/kiosk_stats.hpp"

namespace skin {

bool writePngAtomically(const std::string& path, int width, int height,
                        const std::vector<std::uint8_t>& rgba, std::string* error) {
  int length = 0;
  unsigned char* png = stbi_write_png_to_mem(rgba.data(), width * 4, width, height, 4, &length);
  if (png == nullptr) {
    *error = path + ": PNG encoding failed (out of memory)";
    return false;
  }
  const bool ok = writeFileAtomically(
      path, std::string(reinterpret_cast<const char*>(png), static_cast<std::size_t>(length)),
      error);
  STBIW_FREE(png);
  return ok;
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
