// The whole renderer through the program-binary cache: a second Renderer builds every program
// it needs from the binaries the first one stored, compiles none, and draws the same image.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "gl/program_binary_cache.hpp"
#include "gl_test_env.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"

namespace skin {
namespace {

namespace fs = std::filesystem;

class ProgramCacheStartupTest : public test::GlTest {
 protected:
  void TearDown() override {
    ProgramBinaryCache::configure(std::nullopt);
    if (!folder_.empty()) fs::remove_all(folder_);
  }
  fs::path folder_;
};

RenderSettings smallSettings() {
  RenderSettings s;
  s.width = 96;
  s.height = 64;
  s.light_map_size = 256;
  s.shadow_map_size = 256;
  return s;
}

TEST_F(ProgramCacheStartupTest, SecondRendererCompilesNothingAndDrawsTheSame) {
  if (ProgramBinaryCache::supportedFormats().empty())
    GTEST_SKIP() << caps().renderer << " reports GL_NUM_PROGRAM_BINARY_FORMATS = 0";
  char pattern[] = "/tmp/skin-startup-cache-XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  folder_ = pattern;
  ProgramBinaryCache::configure(folder_);
  const Scene head = makeDefaultHeadScene({16, 64, 32, false, false});

  ProgramBinaryCache::resetStats();
  std::vector<std::uint8_t> first_image;
  {
    Renderer first(caps(), head, smallSettings());
    first.renderFrame();
    first_image = first.finalImageRgba8();
  }
  const ProgramBinaryCacheStats cold = ProgramBinaryCache::stats();
  EXPECT_GT(cold.misses, 3);  // shadow, irradiance, blur, final at least
  EXPECT_EQ(cold.stores, cold.misses);
  EXPECT_EQ(cold.hits + cold.rejected + cold.store_failures, 0);

  ProgramBinaryCache::resetStats();
  Renderer second(caps(), head, smallSettings());
  second.renderFrame();
  const ProgramBinaryCacheStats warm = ProgramBinaryCache::stats();
  EXPECT_EQ(warm.misses, 0);
  EXPECT_EQ(warm.hits, cold.misses);
  EXPECT_EQ(warm.stores, 0);
  EXPECT_EQ(second.finalImageRgba8(), first_image);
}

}  // namespace
}  // namespace skin
