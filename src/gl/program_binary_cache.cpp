#include "gl/program_binary_cache.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>

namespace skin {
namespace {

// FNV-1a, 64 bit (Fowler, Noll, Vo). The reference layer has its own; gl depends on nothing of
// ours, and a cache key needs no cryptographic strength (the header check and the payload
// checksum, not the hash, are what stand between a hostile file and the driver).
class Fnv1a64 {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= p[i];
      hash_ *= 0x100000001b3ull;
    }
  }
  void text(const std::string& s) {
    const std::uint64_t length = s.size();
    bytes(&length, sizeof(length));
    bytes(s.data(), s.size());
  }
  std::uint64_t digest() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

struct CacheState {
  std::mutex mutex;
  std::optional<std::filesystem::path> folder;
  ProgramBinaryCacheStats stats;
  std::function<void(const std::string&)> warning_sink;
  bool warned = false;
};

CacheState& state() {
  static CacheState s;
  return s;
}

std::string glString(GLenum name) {
  const auto* text = reinterpret_cast<const char*>(glGetString(name));
  return text ? text : "";
}

std::string errnoText(int error_number) {
  return std::strerror(error_number);
}

void drainGlErrors() {
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }
}

void countRejection(const std::string& why) {
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  ++s.stats.misses;
  ++s.stats.rejected;
  s.stats.last_rejection = why;
}

void countStoreFailure(const std::string& line) {
  CacheState& s = state();
  std::function<void(const std::string&)> sink;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    ++s.stats.store_failures;
    if (s.warned) return;
    s.warned = true;
    sink = s.warning_sink;
  }
  const std::string message = line + "; programs are compiled from source";
  if (sink) {
    sink(message);
  } else {
    std::cerr << "skinrender: warning: " << message << "\n";
  }
}

// mkdir -p with mode 0700 for the folders it creates (a cache of driver binaries is the user's
// alone); folders that exist keep their mode. Returns 0 or the errno of the failing mkdir.
int makeFolders(const std::filesystem::path& folder, std::string* failed_at) {
  std::filesystem::path prefix;
  for (const auto& part : folder) {
    prefix /= part;
    if (part == prefix.root_path() || part.empty()) continue;
    if (::mkdir(prefix.c_str(), 0700) == 0 || errno == EEXIST) continue;
    *failed_at = prefix.string();
    return errno;
  }
  struct stat info {};
  if (::stat(folder.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
    *failed_at = folder.string();
    return ENOTDIR;
  }
  return 0;
}

bool writeAll(int fd, const unsigned char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

bool readAll(int fd, unsigned char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t got = ::read(fd, data, size);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    data += got;
    size -= static_cast<std::size_t>(got);
  }
  return true;
}

// A name no other writer (thread or process) uses: pid, a process-wide counter and the clock.
std::filesystem::path temporaryPath(const std::filesystem::path& entry) {
  static std::atomic<unsigned> counter{0};
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  char suffix[80];
  std::snprintf(suffix, sizeof(suffix), ".tmp-%ld-%u-%llx", static_cast<long>(::getpid()),
                counter.fetch_add(1), static_cast<unsigned long long>(ticks));
  std::filesystem::path temporary = entry;
  temporary += suffix;
  return temporary;
}

// Header + payload to `entry` through a fresh temporary (O_EXCL|O_NOFOLLOW: never someone
// else's file or a link planted at the name), fsync'd before the rename so a power cut leaves
// the old entry or the whole new one. Returns "" or one line saying what failed.
std::string writeEntry(const std::filesystem::path& entry, const ProgramBinaryFileHeader& header,
                       const std::vector<unsigned char>& payload) {
  std::string failed_at;
  if (const int error = makeFolders(entry.parent_path(), &failed_at); error != 0)
    return "program cache: " + failed_at + ": mkdir failed (" + errnoText(error) + ")";
  std::filesystem::path temporary;
  int fd = -1;
  for (int attempt = 0; attempt < 4 && fd < 0; ++attempt) {
    temporary = temporaryPath(entry);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0)
    return "program cache: " + temporary.string() + ": open failed (" + errnoText(errno) + ")";
  const auto fail = [&](const char* step) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    return "program cache: " + temporary.string() + ": " + step + " failed (" + errnoText(error) +
           ")";
  };
  if (!writeAll(fd, reinterpret_cast<const unsigned char*>(&header), sizeof(header)) ||
      !writeAll(fd, payload.data(), payload.size()))
    return fail("write");
  if (::fsync(fd) != 0) return fail("fsync");
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    return "program cache: " + temporary.string() + ": close failed (" + errnoText(error) + ")";
  }
  if (::rename(temporary.c_str(), entry.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    return "program cache: " + entry.string() + ": rename into place failed (" + errnoText(error) +
           ")";
  }
  return "";
}

// Reads and checks the entry; "" and the payload when it may go to the driver, else why not.
// `missing` is set when there is no file at all (a plain miss, not a rejection).
std::string readEntry(const std::filesystem::path& entry, const ProgramBinaryKey& key,
                      const std::vector<GLenum>& formats, ProgramBinaryFileHeader* header,
                      std::vector<unsigned char>* payload, bool* missing) {
  *missing = false;
  // O_NONBLOCK: a FIFO planted at the name must not hang start-up (it fails S_ISREG below).
  const int fd = ::open(entry.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENOENT) {
      *missing = true;
      return "no entry";
    }
    return "open failed (" + errnoText(errno) + ")";
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) return "fstat failed (" + errnoText(errno) + ")";
  if (!S_ISREG(info.st_mode)) return "not a regular file";
  const auto size = static_cast<std::uint64_t>(info.st_size);
  if (size > kMaxProgramBinaryFileBytes) return "larger than the cap";
  if (size < sizeof(ProgramBinaryFileHeader)) return "shorter than the header";
  if (!readAll(fd, reinterpret_cast<unsigned char*>(header), sizeof(*header)))
    return "header read failed";
  if (std::memcmp(header->magic, kProgramBinaryMagic, sizeof(kProgramBinaryMagic)) != 0)
    return "wrong magic";
  if (header->version != kProgramBinaryFileVersion) return "wrong file version";
  if (header->driver_hash != key.driver_hash) return "another driver";
  if (header->source_hash != key.source_hash) return "other sources";
  if (header->payload_bytes != size - sizeof(ProgramBinaryFileHeader))
    return "length does not match the file";
  bool known_format = false;
  for (GLenum format : formats) known_format = known_format || format == header->binary_format;
  if (!known_format) return "binary format the context does not accept";
  payload->resize(static_cast<std::size_t>(header->payload_bytes));
  if (!readAll(fd, payload->data(), payload->size())) return "payload read failed";
  Fnv1a64 hash;
  hash.bytes(payload->data(), payload->size());
  if (hash.digest() != header->payload_hash) return "payload checksum mismatch";
  return "";
}

}  // namespace

std::string currentDriverIdentity() {
  return glString(GL_VENDOR) + "\n" + glString(GL_RENDERER) + "\n" + glString(GL_VERSION) + "\n" +
         glString(GL_SHADING_LANGUAGE_VERSION);
}

ProgramBinaryKey programBinaryKey(const std::string& label, const std::string& driver,
                                  const std::vector<std::string>& final_sources) {
  ProgramBinaryKey key;
  key.label = label;
  Fnv1a64 driver_hash;
  driver_hash.text(driver);
  key.driver_hash = driver_hash.digest();
  Fnv1a64 source_hash;
  const std::uint64_t count = final_sources.size();
  source_hash.bytes(&count, sizeof(count));
  for (const auto& source : final_sources) source_hash.text(source);
  key.source_hash = source_hash.digest();
  return key;
}

void ProgramBinaryCache::configure(std::optional<std::filesystem::path> folder) {
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.folder = std::move(folder);
  s.warned = false;
}

std::optional<std::filesystem::path> ProgramBinaryCache::folder() {
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.folder;
}

ProgramBinaryCacheStats ProgramBinaryCache::stats() {
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.stats;
}

void ProgramBinaryCache::resetStats() {
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.stats = {};
}

void ProgramBinaryCache::setWarningSink(std::function<void(const std::string&)> sink) {
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.warning_sink = std::move(sink);
}

std::vector<GLenum> ProgramBinaryCache::supportedFormats() {
  if (glad_glProgramBinary == nullptr || glad_glGetProgramBinary == nullptr) return {};
  GLint count = 0;
  glGetIntegerv(GL_NUM_PROGRAM_BINARY_FORMATS, &count);
  if (glGetError() != GL_NO_ERROR || count <= 0) return {};
  std::vector<GLint> formats(static_cast<std::size_t>(count), 0);
  glGetIntegerv(GL_PROGRAM_BINARY_FORMATS, formats.data());
  if (glGetError() != GL_NO_ERROR) return {};
  return std::vector<GLenum>(formats.begin(), formats.end());
}

std::filesystem::path ProgramBinaryCache::entryPath(const ProgramBinaryKey& key) {
  const auto folder = ProgramBinaryCache::folder();
  if (!folder) return {};
  // Named by driver and sources together, so two drivers (EGL and OSMesa, or before and after
  // an upgrade) keep their own entries side by side.
  Fnv1a64 name_hash;
  name_hash.bytes(&key.driver_hash, sizeof(key.driver_hash));
  name_hash.bytes(&key.source_hash, sizeof(key.source_hash));
  char name[48];
  std::snprintf(name, sizeof(name), "program-%016llx.bin",
                static_cast<unsigned long long>(name_hash.digest()));
  return *folder / name;
}

bool ProgramBinaryCache::load(GLuint program, const ProgramBinaryKey& key,
                              const std::vector<GLenum>& formats) {
  const std::filesystem::path entry = entryPath(key);
  if (entry.empty()) return false;
  ProgramBinaryFileHeader header{};
  std::vector<unsigned char> payload;
  bool missing = false;
  const std::string refusal = readEntry(entry, key, formats, &header, &payload, &missing);
  if (missing) {
    CacheState& s = state();
    std::lock_guard<std::mutex> lock(s.mutex);
    ++s.stats.misses;
    return false;
  }
  if (!refusal.empty()) {
    countRejection(key.label + ": " + refusal);
    return false;
  }
  glProgramBinary(program, header.binary_format, payload.data(),
                  static_cast<GLsizei>(payload.size()));
  GLint linked = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  // A driver that refuses a binary (rebuilt with the same version string, another GPU of the
  // same name) reports it through the link status; the error flag it may also set is ours.
  drainGlErrors();
  if (linked != GL_TRUE) {
    countRejection(key.label + ": the driver did not link the binary");
    return false;
  }
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  ++s.stats.hits;
  return true;
}

void ProgramBinaryCache::store(GLuint program, const ProgramBinaryKey& key) {
  const std::filesystem::path entry = entryPath(key);
  if (entry.empty()) return;
  GLint length = 0;
  glGetProgramiv(program, GL_PROGRAM_BINARY_LENGTH, &length);
  if (glGetError() != GL_NO_ERROR || length <= 0 ||
      static_cast<std::size_t>(length) >
          kMaxProgramBinaryFileBytes - sizeof(ProgramBinaryFileHeader)) {
    countStoreFailure("program cache: " + key.label + ": the driver returned no binary (" +
                      std::to_string(length) + " bytes)");
    return;
  }
  std::vector<unsigned char> payload(static_cast<std::size_t>(length));
  GLsizei written = 0;
  GLenum format = 0;
  glGetProgramBinary(program, length, &written, &format, payload.data());
  if (glGetError() != GL_NO_ERROR || written <= 0) {
    countStoreFailure("program cache: " + key.label + ": glGetProgramBinary failed");
    return;
  }
  payload.resize(static_cast<std::size_t>(written));
  ProgramBinaryFileHeader header{};
  std::memcpy(header.magic, kProgramBinaryMagic, sizeof(kProgramBinaryMagic));
  header.version = kProgramBinaryFileVersion;
  header.binary_format = format;
  header.driver_hash = key.driver_hash;
  header.source_hash = key.source_hash;
  header.payload_bytes = payload.size();
  Fnv1a64 hash;
  hash.bytes(payload.data(), payload.size());
  header.payload_hash = hash.digest();
  const std::string failure = writeEntry(entry, header, payload);
  if (!failure.empty()) {
    countStoreFailure(failure);
    return;
  }
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  ++s.stats.stores;
}

void ProgramBinaryCache::noteUnsupported() {
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  ++s.stats.unsupported;
}

}  // namespace skin
