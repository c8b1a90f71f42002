// `--dump-every N DIR --keep K`: frames as PNG, each written to a fresh temporary name, synced,
// and renamed into place, so a consumer never reads a half-written file (base/atomic_file.hpp).
// Only the last K of this run are kept. A directory that stops being writable (gone, replaced by
// a file) costs one warning, not one per frame: the kiosk keeps rendering and the frames already
// written stay as they were. A write that fails (a full disk, an I/O error) makes room: the
// oldest dump of this run is removed before the next write, so dumping resumes with fewer than K.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "base/atomic_file.hpp"

namespace skin {

class FrameDumper {
 public:
  // `write_call` replaces write(2) (tests: a disk that fills up); empty: the real one.
  FrameDumper(std::string dir, int keep, WriteCall write_call = {});

  // Writes frame `frame`; returns the warning to print when this is the first failure since the
  // last success (or the first time dumps are removed early to make room), else "".
  std::string dump(std::int64_t frame, int width, int height,
                   const std::vector<std::uint8_t>& rgba);

  const std::string& dir() const { return dir_; }
  std::int64_t written() const { return written_; }
  std::int64_t failed() const { return failed_; }
  // Dumps removed before --keep asked, to make room after a failed write.
  std::int64_t evicted() const { return evicted_; }
  bool failing() const { return failing_; }
  static std::string fileName(std::int64_t frame);  // "frame-00000042.png"

 private:
  // Removes the oldest kept dump, never the newest: the last whole frame stays.
  bool evictOldest();

  std::string dir_;
  int keep_;
  WriteCall write_call_;
  std::deque<std::string> kept_;  // oldest first
  std::int64_t written_ = 0;
  std::int64_t failed_ = 0;
  std::int64_t evicted_ = 0;
  bool failing_ = false;
  bool room_needed_ = false;  // the last write failed writing its bytes
  bool eviction_warned_ = false;
};

// PNG-encodes and writes atomically, checking write(), fsync() and close() (so ENOSPC is seen;
// stbi_write_png ignores fwrite errors). false with the reason.
bool writePngAtomically(const std::string& path, int width, int height,
                        const std::vector<std::uint8_t>& rgba, std::string* error);

}  // namespace skin
