#include "base/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace skin {

std::string AtomicWriteResult::message(const std::string& path) const {
  const std::string why = std::string(" (") + std::strerror(error_number) + ")";
  switch (failed_step) {
    case Step::kNone:
      return "";
    case Step::kOpen:
      return temporary_path + ": open failed" + why;
    case Step::kWrite:
      return temporary_path + ": write failed" + why;
    case Step::kClose:
      return temporary_path + ": close failed" + why;
    case Step::kRename:
      return path + ": rename into place failed" + why;
  }
  return "";
}

AtomicWriteResult writeBytesAtomically(const std::string& path, const void* bytes, std::size_t size,
                                       const std::string& temporary_path) {
  AtomicWriteResult result;
  result.temporary_path = temporary_path;
  const auto fail = [&](AtomicWriteResult::Step step, int error_number) {
    result.failed_step = step;
    result.error_number = error_number;
    if (step != AtomicWriteResult::Step::kOpen) std::remove(temporary_path.c_str());
    return result;
  };
  // 0666 less the umask, as fopen() and std::ofstream create files.
  const int fd = ::open(temporary_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return fail(AtomicWriteResult::Step::kOpen, errno);
  const auto* data = static_cast<const char*>(bytes);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // write() returning 0 for a non-empty buffer means no room: report it as such.
      const int error_number = n < 0 ? errno : ENOSPC;
      ::close(fd);
      return fail(AtomicWriteResult::Step::kWrite, error_number);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) return fail(AtomicWriteResult::Step::kClose, errno);
  if (std::rename(temporary_path.c_str(), path.c_str()) != 0) {
    return fail(AtomicWriteResult::Step::kRename, errno);
  }
  return result;
}

bool writeFileAtomically(const std::string& path, const std::string& bytes, std::string* error) {
  const AtomicWriteResult result =
      writeBytesAtomically(path, bytes.data(), bytes.size(), path + ".tmp");
  if (!result.ok()) *error = result.message(path);
  return result.ok();
}

}  // namespace skin
