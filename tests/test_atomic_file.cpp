// The one atomic write: the target holds either its old bytes or all the new ones, the
// temporary never stays behind, and a failure names the step and errno.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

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
  EXPECT_EQ(error, path + ".tmp: open failed (" + std::strerror(ENOENT) + ")");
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

}  // namespace
}  // namespace skin
