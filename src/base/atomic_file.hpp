// Writing a file so that a reader sees either the old file or the whole new one, never half:
// the bytes go to a temporary name beside it, every write() and close() is checked (so a full
// disk shows up), and only then is the temporary renamed over the target.
#pragma once

#include <cstddef>
#include <string>

namespace skin {

// What went wrong in an atomic write; ok() when nothing did. The temporary is gone either way.
struct AtomicWriteResult {
  enum class Step { kNone, kOpen, kWrite, kClose, kRename };
  Step failed_step = Step::kNone;
  int error_number = 0;        // errno of the failed call
  std::string temporary_path;  // where the bytes went before the rename

  bool ok() const { return failed_step == Step::kNone; }
  // "<temporary>: write failed (No space left on device)", or for the rename
  // "<path>: rename into place failed (...)"; "" when ok().
  std::string message(const std::string& path) const;
};

// Writes `size` bytes to `path` through `temporary_path` (which must be on the same file system)
// + rename. The previous file at `path` stays as it was unless the whole write succeeded.
AtomicWriteResult writeBytesAtomically(const std::string& path, const void* bytes, std::size_t size,
                                       const std::string& temporary_path);

// The same through `path` + ".tmp"; false with AtomicWriteResult::message() in *error.
bool writeFileAtomically(const std::string& path, const std::string& bytes, std::string* error);

}  // namespace skin
