#include "base/atomic_file.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

namespace skin {

namespace {

// Six characters from [A-Za-z0-9] (62^6, about 5.7e10 names), as mkstemp() draws them; from
// getrandom() so two processes started in the same instant do not draw the same ones.
std::string randomSuffix() {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  std::uint8_t bytes[6];
  if (::getrandom(bytes, sizeof bytes, GRND_NONBLOCK) != static_cast<ssize_t>(sizeof bytes)) {
    std::random_device device;
    for (std::uint8_t& b : bytes) b = static_cast<std::uint8_t>(device());
  }
  std::string suffix;
  for (std::uint8_t b : bytes) suffix += kAlphabet[b % (sizeof kAlphabet - 1)];
  return suffix;
}

std::string folderOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string nameOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// 0666 less the umask, as fopen() and std::ofstream create files.
constexpr mode_t kFileMode = 0666;

}  // namespace

std::string AtomicWriteResult::message(const std::string& path) const {
  const std::string why = std::string(" (") + std::strerror(error_number) + ")";
  switch (failed_step) {
    case Step::kNone:
      return "";
    case Step::kOpen:
      return temporary_path + ": open failed" + why;
    case Step::kWrite:
      return temporary_path + (failed_in_fsync ? ": fsync failed" : ": write failed") + why;
    case Step::kClose:
      return temporary_path + ": close failed" + why;
    case Step::kRename:
      return path + ": rename into place failed" + why;
  }
  return "";
}

AtomicWriteResult writeBytesAtomically(const std::string& path, const void* bytes, std::size_t size,
                                       const AtomicWriteOptions& options) {
  AtomicWriteResult result;
  const auto fail = [&](AtomicWriteResult::Step step, int error_number) {
    result.failed_step = step;
    result.error_number = error_number;
    if (step != AtomicWriteResult::Step::kOpen) ::unlink(result.temporary_path.c_str());
    return result;
  };
  int fd = -1;
  if (!options.temporary_path.empty()) {
    result.temporary_path = options.temporary_path;
    fd = ::open(result.temporary_path.c_str(),
                O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, kFileMode);
  } else {
    const std::string stem = folderOf(path) + "/." + nameOf(path) + ".";
    // A name taken (EEXIST) is drawn again; 100 draws all taken means something else is wrong.
    for (int attempt = 0; attempt < 100; ++attempt) {
      result.temporary_path = stem + randomSuffix();
      fd = ::open(result.temporary_path.c_str(),
                  O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, kFileMode);
      if (fd >= 0 || errno != EEXIST) break;
    }
  }
  if (fd < 0) return fail(AtomicWriteResult::Step::kOpen, errno);
  const auto* data = static_cast<const char*>(bytes);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = options.write_call ? options.write_call(fd, data + done, size - done)
                                         : ::write(fd, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // write() returning 0 for a non-empty buffer means no room: report it as such.
      const int error_number = n < 0 ? errno : ENOSPC;
      ::close(fd);
      return fail(AtomicWriteResult::Step::kWrite, error_number);
    }
    done += static_cast<std::size_t>(n);
  }
  // Before the rename: a file renamed into place must not be one the next power cut empties.
  // Delayed allocation can also first report ENOSPC or EIO here.
  if (::fsync(fd) != 0) {
    const int error_number = errno;
    ::close(fd);
    result.failed_in_fsync = true;
    return fail(AtomicWriteResult::Step::kWrite, error_number);
  }
  if (::close(fd) != 0) return fail(AtomicWriteResult::Step::kClose, errno);
  if (std::rename(result.temporary_path.c_str(), path.c_str()) != 0) {
    return fail(AtomicWriteResult::Step::kRename, errno);
  }
  // The rename is an entry in the folder; without this it may be lost while the data is not.
  const int folder = ::open(folderOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder < 0) {
    result.folder_sync_error_number = errno;
  } else {
    if (::fsync(folder) != 0) result.folder_sync_error_number = errno;
    ::close(folder);
  }
  return result;
}

AtomicWriteResult writeBytesAtomically(const std::string& path, const void* bytes, std::size_t size,
                                       const std::string& temporary_path) {
  AtomicWriteOptions options;
  options.temporary_path = temporary_path;
  return writeBytesAtomically(path, bytes, size, options);
}

bool writeFileAtomically(const std::string& path, const std::string& bytes, std::string* error) {
  const AtomicWriteResult result = writeBytesAtomically(path, bytes.data(), bytes.size());
  if (!result.ok()) *error = result.message(path);
  return result.ok();
}

}  // namespace skin
