// The one atomic write: the target holds either its old bytes or all the new ones, the
// temporary never stays behind, and a failure names the step and errno.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "base/atomic_file.hpp"

namespace fs = std::filesystem;

namespace skin {
namespace {

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skin-atomic-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string contents(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesAllBytesAndLeavesNoTemporary) {
  const std::string path = (dir_ / "stats.json").string();
  std::string error;
  ASSERT_TRUE(writeFileAtomically(path, std::string("first\0second", 12), &error)) << error;
  EXPECT_EQ(contents(path), std::string("first\0second", 12));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  ASSERT_TRUE(writeFileAtomically(path, "replaced", &error)) << error;
  EXPECT_EQ(contents(path), "replaced");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(AtomicFileTest, UsesTheTemporaryItIsGiven) {
  const std::string path = (dir_ / "cache.bin").string();
  const std::string temporary = path + ".tmp.42";
  const std::string bytes = "0123456789";
  const AtomicWriteResult result =
      writeBytesAtomically(path, bytes.data(), bytes.size(), temporary);
  ASSERT_TRUE(result.ok()) << result.message(path);
  EXPECT_EQ(result.temporary_path, temporary);
  EXPECT_EQ(contents(path), bytes);
  EXPECT_FALSE(fs::exists(temporary));
  EXPECT_EQ(result.message(path), "");
}

TEST_F(AtomicFileTest, MissingDirectoryFailsAtOpenNamingTheTemporary) {
  const std::string path = (dir_ / "gone" / "stats.json").string();
  std::string error;
  EXPECT_FALSE(writeFileAtomically(path, "x", &error));
  // ".stats.json." and six characters drawn at random.
  const std::string stem = (dir_ / "gone" / ".stats.json.").string();
  ASSERT_EQ(error.rfind(stem, 0), 0u) << error;
  EXPECT_EQ(error.substr(stem.size() + 6),
            ": open failed (" + std::string(std::strerror(ENOENT)) + ")");
  const AtomicWriteResult result = writeBytesAtomically(path, "x", 1, path + ".tmp");
  EXPECT_EQ(result.failed_step, AtomicWriteResult::Step::kOpen);
  EXPECT_EQ(result.error_number, ENOENT);
}

TEST_F(AtomicFileTest, FailedRenameRemovesTheTemporaryAndKeepsTheTarget) {
  // A non-empty directory cannot be replaced by a file: the rename fails after a full write.
  const fs::path target = dir_ / "frame.png";
  fs::create_directories(target / "inside");
  std::string error;
  EXPECT_FALSE(writeFileAtomically(target.string(), "png bytes", &error));
  EXPECT_EQ(error.rfind(target.string() + ": rename into place failed (", 0), 0u) << error;
  EXPECT_FALSE(fs::exists(target.string() + ".tmp"));
  EXPECT_TRUE(fs::is_directory(target / "inside"));
  const AtomicWriteResult result =
      writeBytesAtomically(target.string(), "x", 1, target.string() + ".tmp");
  EXPECT_EQ(result.failed_step, AtomicWriteResult::Step::kRename);
  EXPECT_NE(result.error_number, 0);
}

std::vector<std::string> namesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Without a given temporary, each write draws a fresh hidden name beside the target, created
// with O_EXCL: two writers never share one, and no fixed name can be prepared for them.
TEST_F(AtomicFileTest, TemporaryNamesAreFreshHiddenAndBesideTheTarget) {
  const std::string path = (dir_ / "frame.png").string();
  std::vector<std::string> temporaries;
  AtomicWriteOptions options;
  options.write_call = [&](int fd, const void* bytes, std::size_t size) {
    // What is in the folder while the bytes go out: the temporary alone.
    for (const std::string& name : namesIn(dir_)) {
      if (name != "frame.png") temporaries.push_back(name);
    }
    return ::write(fd, bytes, size);
  };
  for (int i = 0; i < 3; ++i) {
    const AtomicWriteResult r = writeBytesAtomically(path, "abc", 3, options);
    ASSERT_TRUE(r.ok()) << r.message(path);
    EXPECT_EQ(r.folder_sync_error_number, 0) << std::strerror(r.folder_sync_error_number);
  }
  ASSERT_EQ(temporaries.size(), 3u);
  for (const std::string& name : temporaries) {
    EXPECT_EQ(name.rfind(".frame.png.", 0), 0u) << name;
    EXPECT_EQ(name.size(), std::string(".frame.png.").size() + 6) << name;
  }
  EXPECT_NE(temporaries[0], temporaries[1]);
  EXPECT_NE(temporaries[1], temporaries[2]);
  EXPECT_EQ(namesIn(dir_), std::vector<std::string>{"frame.png"});
}

// A symlink planted at a caller's fixed temporary name is not written through.
TEST_F(AtomicFileTest, SymlinkAtTheNamedTemporaryIsNotFollowed) {
  const fs::path victim = dir_ / "victim.txt";
  std::ofstream(victim.string()) << "keep me";
  const std::string path = (dir_ / "out.png").string();
  fs::create_symlink(victim, path + ".tmp");
  const AtomicWriteResult r = writeBytesAtomically(path, "evil", 4, path + ".tmp");
  EXPECT_EQ(r.failed_step, AtomicWriteResult::Step::kOpen);
  EXPECT_EQ(r.error_number, ELOOP);
  EXPECT_EQ(contents(victim), "keep me");
  EXPECT_FALSE(fs::exists(path));
}

// A full disk: the failed write names ENOSPC, removes the temporary and keeps the old file.
TEST_F(AtomicFileTest, FailedWriteKeepsTheOldFileAndRemovesTheTemporary) {
  const std::string path = (dir_ / "stats.json").string();
  std::string error;
  ASSERT_TRUE(writeFileAtomically(path, "old", &error)) << error;
  AtomicWriteOptions options;
  options.write_call = [](int fd, const void* bytes, std::size_t size) -> ssize_t {
    if (size > 2) return ::write(fd, bytes, 2);  // a short write first, then no room
    errno = ENOSPC;
    return -1;
  };
  const AtomicWriteResult r = writeBytesAtomically(path, "new bytes", 9, options);
  EXPECT_EQ(r.failed_step, AtomicWriteResult::Step::kWrite);
  EXPECT_EQ(r.error_number, ENOSPC);
  EXPECT_TRUE(r.failedWritingBytes());
  EXPECT_EQ(r.message(path), r.temporary_path + ": write failed (" + std::strerror(ENOSPC) + ")");
  EXPECT_EQ(contents(path), "old");
  EXPECT_EQ(namesIn(dir_), std::vector<std::string>{"stats.json"});
}

}  // namespace
}  // namespace skin
