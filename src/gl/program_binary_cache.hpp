// Linked programs kept on disk (glProgramBinary, GLES 3.0 core), so a kiosk that boots every day
// links its shaders from the driver's own binaries instead of compiling GLSL each time. One file
// per program, named by the driver and the sources; every file is treated as hostile: capped in
// size before it is read, its header checked against the key and the context, its payload
// checksummed, and anything that does not fit is ignored and overwritten by a fresh compile.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gl/gl.hpp"

namespace skin {

// What a cached binary is valid for: the driver that made it and the exact sources it was
// linked from.
struct ProgramBinaryKey {
  std::string label;              // "fullscreen.vert+copy_tap.frag", for messages
  std::uint64_t driver_hash = 0;  // of GL_VENDOR, GL_RENDERER, GL_VERSION, GLSL version
  std::uint64_t source_hash = 0;  // of the sources as compiled, defines included
};

// "<vendor>\n<renderer>\n<version>\n<shading language version>" of the current context: a driver
// update changes GL_VERSION (Mesa names its release there), which retires every entry.
std::string currentDriverIdentity();

// FNV-1a, 64 bit, over `driver` and over each source (length-prefixed, so moving text from one
// shader to the next changes the hash).
ProgramBinaryKey programBinaryKey(const std::string& label, const std::string& driver,
                                  const std::vector<std::string>& final_sources);

// The file layout: this header, then `payload_bytes` of glGetProgramBinary output. Native byte
// order: a cache folder belongs to one machine. Public so tests can damage entries precisely.
struct ProgramBinaryFileHeader {
  char magic[8];  // kProgramBinaryMagic
  std::uint32_t version;
  std::uint32_t binary_format;  // as glGetProgramBinary returned it
  std::uint64_t driver_hash;
  std::uint64_t source_hash;
  std::uint64_t payload_bytes;
  std::uint64_t payload_hash;  // FNV-1a 64 of the payload: a flipped bit never reaches the driver
};
inline constexpr char kProgramBinaryMagic[8] = {'S', 'K', 'I', 'N', 'P', 'R', 'G', 'B'};
inline constexpr std::uint32_t kProgramBinaryFileVersion = 1;
// Larger files are not read at all. Mesa's binaries of our largest program are ~100 KiB; a
// vendor driver's a few hundred.
inline constexpr std::size_t kMaxProgramBinaryFileBytes = 16u << 20;

// Counts since the last resetStats(), for tests and for start-up reports.
struct ProgramBinaryCacheStats {
  int hits = 0;            // programs linked from a cached binary
  int misses = 0;          // looked up without a usable entry, so compiled from source
  int rejected = 0;        // of the misses: an entry was there but was refused or failed to load
  int stores = 0;          // entries written
  int store_failures = 0;  // entries that could not be written (a warning, never an error)
  int unsupported = 0;     // programs compiled without lookup: the context has no binary format
  std::string last_rejection;  // why the last entry was refused: "wrong magic", ...
};

// The process-wide cache that Program's constructor consults. Off until configure() names a
// folder; all members are safe to call from several threads.
class ProgramBinaryCache {
 public:
  // `folder` (created 0700 when first written) or nullopt for no cache. Resets the one-warning
  // limit, not the stats.
  static void configure(std::optional<std::filesystem::path> folder);
  static std::optional<std::filesystem::path> folder();
  static bool enabled() { return folder().has_value(); }

  static ProgramBinaryCacheStats stats();
  static void resetStats();
  // Where warnings go (default: "skinrender: warning: <line>" on stderr); nullptr restores it.
  // Only the first failed write after configure() warns; later ones are only counted.
  static void setWarningSink(std::function<void(const std::string&)> sink);

  // The binary formats the current context accepts (empty: GL_NUM_PROGRAM_BINARY_FORMATS = 0).
  static std::vector<GLenum> supportedFormats();
  // The entry's path for `key` in the configured folder (empty when off).
  static std::filesystem::path entryPath(const ProgramBinaryKey& key);

  // Program's side. load(): true when `program` (fresh, no shaders attached) is now linked from
  // the entry for `key`; false on any miss, and the program must then be linked from source.
  // The caller checks enabled() and passes the context's supportedFormats() (non-empty).
  static bool load(GLuint program, const ProgramBinaryKey& key, const std::vector<GLenum>& formats);
  // Writes the binary of linked `program` (linked with GL_PROGRAM_BINARY_RETRIEVABLE_HINT) as
  // the entry for `key`, atomically; a failure is counted and warned about, never thrown.
  static void store(GLuint program, const ProgramBinaryKey& key);
  // Counts a program compiled because the context has no binary formats.
  static void noteUnsupported();
};

}  // namespace skin
