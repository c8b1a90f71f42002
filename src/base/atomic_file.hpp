// Writing a file so that a reader sees either the old file or the whole new one, never half:
// the bytes go to a temporary beside it, every write(), fsync() and close() is checked (so a full
// disk shows up), the temporary is renamed over the target, and the folder is synced so the
// rename itself survives a power cut.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <string>

namespace skin {

// What went wrong in an atomic write; ok() when nothing did. The temporary is gone either way.
struct AtomicWriteResult {
  enum class Step { kNone, kOpen, kWrite, kClose, kRename };
  Step failed_step = Step::kNone;
  int error_number = 0;        // errno of the failed call
  std::string temporary_path;  // where the bytes went before the rename
  // kWrite: the bytes were written but fsync() failed (delayed allocation's ENOSPC, EIO).
  bool failed_in_fsync = false;
  // errno of the folder's fsync() after the rename (0: synced). The file is in place either
  // way, so this is not a failure: some file systems cannot sync a folder at all (EINVAL).
  int folder_sync_error_number = 0;

  bool ok() const { return failed_step == Step::kNone; }
  // A step that ran out of room or hit an I/O error: write(), fsync() or close() of the bytes.
  bool failedWritingBytes() const {
    return failed_step == Step::kWrite || failed_step == Step::kClose;
  }
  // "<temporary>: write failed (No space left on device)", or for the rename
  // "<path>: rename into place failed (...)"; "" when ok().
  std::string message(const std::string& path) const;
};

// The write(2) an atomic write calls; tests put one in its place that fails as a full disk does.
using WriteCall = std::function<ssize_t(int fd, const void* bytes, std::size_t size)>;

struct AtomicWriteOptions {
  // Empty: a fresh name ".<target's name>.XXXXXX" beside the target, created with
  // O_CREAT|O_EXCL|O_NOFOLLOW so that neither a second writer nor a planted symlink is written
  // through. Given: that name (O_TRUNC|O_NOFOLLOW), for callers that name their own.
  std::string temporary_path;
  WriteCall write_call;  // empty: ::write
};

// Writes `size` bytes to `path` through a temporary on the same file system + rename. The
// previous file at `path` stays as it was unless the whole write succeeded.
AtomicWriteResult writeBytesAtomically(const std::string& path, const void* bytes, std::size_t size,
                                       const AtomicWriteOptions& options = {});
// The same through the named `temporary_path` (which must be on the same file system).
AtomicWriteResult writeBytesAtomically(const std::string& path, const void* bytes, std::size_t size,
                                       const std::string& temporary_path);

// The same through a fresh temporary name; false with AtomicWriteResult::message() in *error.
bool writeFileAtomically(const std::string& path, const std::string& bytes, std::string* error);

}  // namespace skin
