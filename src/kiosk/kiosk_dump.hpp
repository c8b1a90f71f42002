// `--dump-every N DIR --keep K`: frames as PNG, each written to a temporary name, checked, and
// renamed into place, so a consumer never reads a half-written file. Only the last K of this
// run are kept. A directory that stops being writable (gone, replaced by a file, disk full)
// costs one warning, not one per frame: the kiosk keeps rendering and the frames already
// written stay as they were.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace skin {

class FrameDumper {
 public:
  FrameDumper(std::string dir, int keep);

  // Writes frame `frame`; returns the warning to print when this is the first failure since the
  // last success, else "" (also when the write worked).
  std::string dump(std::int64_t frame, int width, int height,
                   const std::vector<std::uint8_t>& rgba);

  const std::string& dir() const { return dir_; }
  std::int64_t written() const { return written_; }
  std::int64_t failed() const { return failed_; }
  bool failing() const { return failing_; }
  static std::string fileName(std::int64_t frame);  // "frame-00000042.png"

 private:
  std::string dir_;
  int keep_;
  std::deque<std::string> kept_;  // oldest first
  std::int64_t written_ = 0;
  std::int64_t failed_ = 0;
  bool failing_ = false;
};

// PNG-encodes and writes through `path.tmp` + rename, checking write() and close() (so ENOSPC
// is seen; stbi_write_png ignores fwrite errors). false with the reason.
bool writePngAtomically(const std::string& path, int width, int height,
                        const std::vector<std::uint8_t>& rgba, std::string* error);

}  // namespace skin
