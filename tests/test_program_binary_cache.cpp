// The program-binary cache: the second construction of a program links from the file the first
// wrote, and draws the same; every damaged or foreign entry (truncated, wrong magic, wrong
// format, a giant length, a flipped byte, garbage the driver refuses, a planted link) falls back
// to compiling and is rewritten; another driver or other sources miss; a folder that cannot be
// written only warns, once.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "gl/objects.hpp"
#include "gl/program.hpp"
#include "gl/program_binary_cache.hpp"
#include "gl/texture.hpp"
#include "gl_test_env.hpp"

namespace skin {
namespace {

namespace fs = std::filesystem;

const char* const kVertex = "fullscreen.vert";
const char* const kFragment = "texture_view.frag";

std::vector<unsigned char> readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeFile(const fs::path& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

ProgramBinaryFileHeader headerOf(const std::vector<unsigned char>& file) {
  ProgramBinaryFileHeader header{};
  if (file.size() >= sizeof(header)) std::memcpy(&header, file.data(), sizeof(header));
  return header;
}

void setHeader(std::vector<unsigned char>* file, const ProgramBinaryFileHeader& header) {
  std::memcpy(file->data(), &header, sizeof(header));
}

// Files in `folder` whose names start with `prefix`.
int filesStartingWith(const fs::path& folder, const std::string& prefix) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename().string().rfind(prefix, 0) == 0) ++count;
  return count;
}

// Mesa offers its one format only while its own shader disk cache is on
// (MESA_SHADER_CACHE_DISABLE=true makes it 0); a driver without formats is tested by
// ReportsFormatsAndCompilesWithoutThem alone.
#define SKIP_WITHOUT_BINARY_FORMATS()                                                  \
  do {                                                                                 \
    if (formats_.empty())                                                              \
      GTEST_SKIP() << caps().renderer << " reports GL_NUM_PROGRAM_BINARY_FORMATS = 0"; \
  } while (false)

class ProgramBinaryCacheTest : public test::GlTest {
 protected:
  void SetUp() override {
    test::GlTest::SetUp();
    if (IsSkipped()) return;
    char pattern[] = "/tmp/skin-program-cache-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    folder_ = pattern;
    ProgramBinaryCache::configure(folder_ / "programs");
    ProgramBinaryCache::resetStats();
    ProgramBinaryCache::setWarningSink(
        [this](const std::string& line) { warnings_.push_back(line); });
    formats_ = ProgramBinaryCache::supportedFormats();
  }
  void TearDown() override {
    ProgramBinaryCache::configure(std::nullopt);
    ProgramBinaryCache::setWarningSink(nullptr);
    if (!folder_.empty()) {
      std::error_code ec;
      fs::permissions(folder_, fs::perms::owner_all, fs::perm_options::add, ec);
      fs::remove_all(folder_, ec);
    }
  }
  fs::path entry() const {
    return ProgramBinaryCache::entryPath(Program::binaryKey(kVertex, kFragment));
  }

  fs::path folder_;
  std::vector<std::string> warnings_;
  std::vector<GLenum> formats_;
};

// Draws `program` (texture_view.frag, one channel) over a 4x4 texture and reads it back: the red
// channel replicated, alpha 1. Proves a loaded binary runs, uniforms and sampler included.
std::vector<std::uint8_t> drawWith(const Program& program) {
  std::vector<std::uint8_t> texels(4 * 4 * 4);
  for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = static_cast<std::uint8_t>(i * 13);
  const Texture2D source(4, 4, formats::kRgba8, texels.data(), {GL_NEAREST, GL_NEAREST},
                         "cache test source");
  const RenderTarget target(4, 4, formats::kRgba8, DepthAttachment::kNone, "cache test target");
  const VertexArrayName vao = genVertexArray();
  target.bindForDrawing();
  program.use();
  source.bind(0);
  program.set("u_texture", 0);
  program.set("u_single_channel", 1);
  program.set("u_target_size", glm::vec2(4.0f, 4.0f));
  glBindVertexArray(vao.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  checkGl("cache test draw");
  return target.readRgba8();
}

std::vector<std::uint8_t> expectedDraw() {
  std::vector<std::uint8_t> expected(4 * 4 * 4);
  for (std::size_t texel = 0; texel < 16; ++texel) {
    const auto red = static_cast<std::uint8_t>(texel * 4 * 13);
    expected[texel * 4 + 0] = expected[texel * 4 + 1] = expected[texel * 4 + 2] = red;
    expected[texel * 4 + 3] = 255;
  }
  return expected;
}

TEST_F(ProgramBinaryCacheTest, ReportsFormatsAndCompilesWithoutThem) {
  RecordProperty("program_binary_formats", static_cast<int>(formats_.size()));
  std::cout << caps().renderer << " (" << caps().version << "): " << formats_.size()
            << " program binary format(s)\n";
  const Program program(kVertex, kFragment);
  EXPECT_EQ(drawWith(program), expectedDraw());
  const ProgramBinaryCacheStats stats = ProgramBinaryCache::stats();
  if (formats_.empty()) {
    EXPECT_EQ(stats.unsupported, 1);
    EXPECT_EQ(stats.misses + stats.hits + stats.stores, 0);
    EXPECT_FALSE(fs::exists(folder_ / "programs"));
  } else {
    EXPECT_EQ(stats.unsupported, 0);
    EXPECT_EQ(stats.misses, 1);
  }
}

TEST_F(ProgramBinaryCacheTest, SecondConstructionLoadsTheStoredBinary) {
  SKIP_WITHOUT_BINARY_FORMATS();
  const Program compiled(kVertex, kFragment);
  EXPECT_FALSE(compiled.loadedFromBinaryCache());
  ProgramBinaryCacheStats stats = ProgramBinaryCache::stats();
  EXPECT_EQ(stats.misses, 1);
  EXPECT_EQ(stats.rejected, 0);
  EXPECT_EQ(stats.stores, 1);
  ASSERT_TRUE(fs::is_regular_file(entry()));
  // Written atomically: no temporary left beside it, and only its owner may read it.
  EXPECT_EQ(filesStartingWith(folder_ / "programs", "program-"), 1);
  EXPECT_EQ((fs::status(folder_ / "programs").permissions() & fs::perms::all),
            fs::perms::owner_all);
  EXPECT_EQ((fs::status(entry()).permissions() & fs::perms::all),
            fs::perms::owner_read | fs::perms::owner_write);
  const ProgramBinaryFileHeader header = headerOf(readFile(entry()));
  EXPECT_EQ(std::memcmp(header.magic, kProgramBinaryMagic, sizeof(header.magic)), 0);
  EXPECT_EQ(header.payload_bytes + sizeof(header), fs::file_size(entry()));

  const Program loaded(kVertex, kFragment);
  EXPECT_TRUE(loaded.loadedFromBinaryCache());
  stats = ProgramBinaryCache::stats();
  EXPECT_EQ(stats.hits, 1);
  EXPECT_EQ(stats.misses, 1);
  EXPECT_EQ(stats.stores, 1);  // a hit writes nothing
  EXPECT_EQ(drawWith(loaded), expectedDraw());
  EXPECT_EQ(drawWith(compiled), expectedDraw());
  EXPECT_TRUE(warnings_.empty());
}

// Each damage is made to a good entry; the next construction must compile (a miss, counted as
// rejected), draw correctly, and leave a good entry that the one after loads.
struct Damage {
  const char* name;
  const char* rejection;  // ProgramBinaryCacheStats::last_rejection ends with this
  std::function<void(const fs::path& entry, const std::vector<GLenum>& formats)> apply;
};

std::vector<Damage> damages() {
  return {
      {"truncated", "length does not match the file",
       [](const fs::path& entry, const std::vector<GLenum>&) {
         std::vector<unsigned char> file = readFile(entry);
         file.resize(file.size() - 7);
         writeFile(entry, file);
       }},
      {"shorter than its header", "shorter than the header",
       [](const fs::path& entry, const std::vector<GLenum>&) {
         std::vector<unsigned char> file = readFile(entry);
         file.resize(sizeof(ProgramBinaryFileHeader) - 1);
         writeFile(entry, file);
       }},
      {"wrong magic", "wrong magic",
       [](const fs::path& entry, const std::vector<GLenum>&) {
         std::vector<unsigned char> file = readFile(entry);
         file[0] ^= 0xff;
         writeFile(entry, file);
       }},
      {"wrong file version", "wrong file version",
       [](const fs::path& entry, const std::vector<GLenum>&) {
         std::vector<unsigned char> file = readFile(entry);
         ProgramBinaryFileHeader header = headerOf(file);
         header.version += 1;
         setHeader(&file, header);
         writeFile(entry, file);
       }},
      {"wrong format", "binary format the context does not accept",
       [](const fs::path& entry, const std::vector<GLenum>& formats) {
         std::vector<unsigned char> file = readFile(entry);
         ProgramBinaryFileHeader header = headerOf(file);
         GLenum other = header.binary_format + 1;
         while (std::find(formats.begin(), formats.end(), other) != formats.end()) ++other;
         header.binary_format = other;
         setHeader(&file, header);
         writeFile(entry, file);
       }},
      {"giant length", "length does not match the file",
       [](const fs::path& entry, const std::vector<GLenum>&) {
         std::vector<unsigned char> file = readFile(entry);
         ProgramBinaryFileHeader header = headerOf(file);
         header.payload_bytes = std::uint64_t{1} << 62;
         setHeader(&file, header);
         writeFile(entry, file);
       }},
      {"larger than the cap (sparse)", "larger than the cap",
       [](const fs::path& entry, const std::vector<GLenum>&) {
         fs::resize_file(entry, kMaxProgramBinaryFileBytes + 1);
       }},
      {"a flipped payload byte", "payload checksum mismatch",
       [](const fs::path& entry, const std::vector<GLenum>&) {
         std::vector<unsigned char> file = readFile(entry);
         file[sizeof(ProgramBinaryFileHeader) +
              (file.size() - sizeof(ProgramBinaryFileHeader)) / 2] ^= 0x10;
         writeFile(entry, file);
       }},
      // A well-formed file whose payload (checksum correct) is garbage: it reaches the driver,
      // which must refuse it through the link status.
      {"checksummed garbage", "the driver did not link the binary",
       [](const fs::path& entry, const std::vector<GLenum>&) {
         std::vector<unsigned char> file = readFile(entry);
         ProgramBinaryFileHeader header = headerOf(file);
         std::vector<unsigned char> payload(file.size() - sizeof(header));
         for (std::size_t i = 0; i < payload.size(); ++i)
           payload[i] = static_cast<unsigned char>(i * 131 + 7);
         std::uint64_t hash = 0xcbf29ce484222325ull;  // FNV-1a 64, as the cache computes it
         for (unsigned char byte : payload) hash = (hash ^ byte) * 0x100000001b3ull;
         header.payload_hash = hash;
         std::memcpy(file.data() + sizeof(header), payload.data(), payload.size());
         setHeader(&file, header);
         writeFile(entry, file);
       }},
      {"a FIFO at its name", "not a regular file",
       [](const fs::path& entry, const std::vector<GLenum>&) {
         fs::remove(entry);
         ASSERT_EQ(mkfifo(entry.c_str(), 0600), 0);
       }},
  };
}

TEST_F(ProgramBinaryCacheTest, DamagedEntriesFallBackToCompilingAndAreRewritten) {
  SKIP_WITHOUT_BINARY_FORMATS();
  { const Program first(kVertex, kFragment); }
  const std::vector<unsigned char> good = readFile(entry());
  ASSERT_GT(good.size(), sizeof(ProgramBinaryFileHeader));
  for (const Damage& damage : damages()) {
    SCOPED_TRACE(damage.name);
    damage.apply(entry(), formats_);
    ProgramBinaryCache::resetStats();
    const Program recompiled(kVertex, kFragment);
    EXPECT_FALSE(recompiled.loadedFromBinaryCache());
    ProgramBinaryCacheStats stats = ProgramBinaryCache::stats();
    EXPECT_EQ(stats.hits, 0);
    EXPECT_EQ(stats.misses, 1);
    EXPECT_EQ(stats.rejected, 1);
    EXPECT_EQ(stats.stores, 1);
    const std::string& why = stats.last_rejection;
    EXPECT_TRUE(why.size() >= std::strlen(damage.rejection) &&
                why.compare(why.size() - std::strlen(damage.rejection), std::string::npos,
                            damage.rejection) == 0)
        << why;
    EXPECT_EQ(drawWith(recompiled), expectedDraw());
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(entry())));
    EXPECT_EQ(fs::file_size(entry()), good.size());

    const Program reloaded(kVertex, kFragment);
    EXPECT_TRUE(reloaded.loadedFromBinaryCache());
    EXPECT_EQ(ProgramBinaryCache::stats().hits, 1);
    EXPECT_EQ(drawWith(reloaded), expectedDraw());
  }
  EXPECT_EQ(filesStartingWith(folder_ / "programs", "program-"), 1);
  EXPECT_TRUE(warnings_.empty());
}

// A link planted at the entry's name is not followed on reading, and writing replaces the link
// itself: the file it points to is never touched.
TEST_F(ProgramBinaryCacheTest, PlantedLinkIsNeitherFollowedNorWrittenThrough) {
  SKIP_WITHOUT_BINARY_FORMATS();
  { const Program first(kVertex, kFragment); }
  const fs::path victim = folder_ / "victim";
  const std::vector<unsigned char> victim_bytes = readFile(entry());  // a valid entry, even
  writeFile(victim, victim_bytes);
  fs::remove(entry());
  fs::create_symlink(victim, entry());
  ProgramBinaryCache::resetStats();
  const Program recompiled(kVertex, kFragment);
  EXPECT_FALSE(recompiled.loadedFromBinaryCache());
  EXPECT_EQ(ProgramBinaryCache::stats().rejected, 1);
  EXPECT_EQ(ProgramBinaryCache::stats().stores, 1);
  EXPECT_FALSE(fs::is_symlink(entry()));
  EXPECT_EQ(readFile(victim), victim_bytes);
}

TEST_F(ProgramBinaryCacheTest, AnotherDriverOrOtherSourcesMiss) {
  SKIP_WITHOUT_BINARY_FORMATS();
  { const Program first(kVertex, kFragment); }
  ASSERT_EQ(ProgramBinaryCache::stats().stores, 1);

  // Other sources (a define): their own entry, not the first one's.
  ProgramBinaryCache::resetStats();
  const Program with_define(kVertex, kFragment, {"SKIN_CACHE_TEST_UNUSED 1"});
  EXPECT_FALSE(with_define.loadedFromBinaryCache());
  EXPECT_EQ(ProgramBinaryCache::stats().misses, 1);
  EXPECT_EQ(ProgramBinaryCache::stats().rejected, 0);
  EXPECT_EQ(filesStartingWith(folder_ / "programs", "program-"), 2);
  EXPECT_NE(Program::binaryKey(kVertex, kFragment, {"SKIN_CACHE_TEST_UNUSED 1"}).source_hash,
            Program::binaryKey(kVertex, kFragment).source_hash);

  // Another driver: its key names another file, so nothing is found...
  const ProgramBinaryKey ours = Program::binaryKey(kVertex, kFragment);
  ProgramBinaryKey theirs =
      programBinaryKey(ours.label, currentDriverIdentity() + " (rebuilt)", {"unused"});
  theirs.source_hash = ours.source_hash;
  EXPECT_NE(theirs.driver_hash, ours.driver_hash);
  ASSERT_NE(ProgramBinaryCache::entryPath(theirs), entry());
  ProgramBinaryCache::resetStats();
  {
    const ProgramName program(glCreateProgram());
    EXPECT_FALSE(ProgramBinaryCache::load(program.get(), theirs, formats_));
  }
  EXPECT_EQ(ProgramBinaryCache::stats().misses, 1);
  EXPECT_EQ(ProgramBinaryCache::stats().rejected, 0);
  // ...and our entry copied to its name is refused by the header's driver hash.
  fs::copy_file(entry(), ProgramBinaryCache::entryPath(theirs));
  {
    const ProgramName program(glCreateProgram());
    EXPECT_FALSE(ProgramBinaryCache::load(program.get(), theirs, formats_));
  }
  EXPECT_EQ(ProgramBinaryCache::stats().rejected, 1);
  EXPECT_EQ(ProgramBinaryCache::stats().last_rejection, ours.label + ": another driver");
  EXPECT_EQ(ProgramBinaryCache::stats().hits, 0);
}

TEST_F(ProgramBinaryCacheTest, UnwritableFolderOnlyWarnsOnce) {
  SKIP_WITHOUT_BINARY_FORMATS();
  // A folder below a regular file cannot be made, even by root (whom permissions do not stop).
  writeFile(folder_ / "a-file", {1, 2, 3});
  ProgramBinaryCache::configure(folder_ / "a-file" / "programs");
  const Program first(kVertex, kFragment);
  const Program second(kVertex, kFragment, {"SKIN_CACHE_TEST_UNUSED 1"});
  EXPECT_EQ(drawWith(first), expectedDraw());
  EXPECT_EQ(drawWith(second), expectedDraw());
  const ProgramBinaryCacheStats stats = ProgramBinaryCache::stats();
  EXPECT_EQ(stats.misses, 2);
  EXPECT_EQ(stats.stores, 0);
  EXPECT_EQ(stats.store_failures, 2);
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_NE(warnings_[0].find((folder_ / "a-file").string()), std::string::npos) << warnings_[0];
  EXPECT_NE(warnings_[0].find("Not a directory"), std::string::npos) << warnings_[0];
  EXPECT_EQ(warnings_[0].find('\n'), std::string::npos);

  // A folder without write permission, where permissions apply (not as root).
  if (geteuid() != 0) {
    warnings_.clear();
    const fs::path read_only = folder_ / "read-only";
    fs::create_directory(read_only);
    fs::permissions(read_only, fs::perms::owner_read | fs::perms::owner_exec);
    ProgramBinaryCache::configure(read_only);
    ProgramBinaryCache::resetStats();
    const Program third(kVertex, kFragment);
    EXPECT_EQ(drawWith(third), expectedDraw());
    EXPECT_EQ(ProgramBinaryCache::stats().store_failures, 1);
    ASSERT_EQ(warnings_.size(), 1u);
    EXPECT_NE(warnings_[0].find("Permission denied"), std::string::npos) << warnings_[0];
    fs::permissions(read_only, fs::perms::owner_all);
  }
}

TEST_F(ProgramBinaryCacheTest, OffByDefaultCompilesAndTouchesNothing) {
  ProgramBinaryCache::configure(std::nullopt);
  const Program program(kVertex, kFragment);
  EXPECT_FALSE(program.loadedFromBinaryCache());
  const ProgramBinaryCacheStats stats = ProgramBinaryCache::stats();
  EXPECT_EQ(stats.hits + stats.misses + stats.stores + stats.unsupported, 0);
  EXPECT_FALSE(fs::exists(folder_ / "programs"));
}

}  // namespace
}  // namespace skin
