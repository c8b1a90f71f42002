// The headless context: what each platform gives, and errors by name.
#include <gtest/gtest.h>

#include <cstdlib>

#include "gl/objects.hpp"
#include "gl_test_env.hpp"
#include "platform/egl_errors.hpp"

namespace skin {
namespace {

class PlatformTest : public test::GlTest {};

TEST_F(PlatformTest, ContextOffersTheGles3FeatureLevel) {
  const std::string platform = test::glEnvironment().context->platformName();
  if (platform == "egl") {
    EXPECT_TRUE(caps().is_gles) << caps().version;
    EXPECT_GE(caps().major, 3);
  } else {
    EXPECT_FALSE(caps().is_gles) << caps().version;
    EXPECT_GE(caps().major * 10 + caps().minor, 43) << caps().version;
  }
  EXPECT_FALSE(caps().renderer.empty());
  EXPECT_GE(caps().max_texture_size, 2048);
}

TEST_F(PlatformTest, TimerQueriesAreAvailableOnMesa) {
  // llvmpipe offers EXT_disjoint_timer_query on GLES and timer queries in core GL.
  if (caps().renderer.find("llvmpipe") == std::string::npos) GTEST_SKIP() << "not llvmpipe";
  EXPECT_TRUE(caps().timer_query);
}

TEST_F(PlatformTest, GlObjectsAreCountedAndReleased) {
  const int before = liveGlObjects();
  {
    TextureName a = genTexture();
    BufferName b = genBuffer();
    EXPECT_EQ(liveGlObjects(), before + 2);
    TextureName moved = std::move(a);
    EXPECT_EQ(liveGlObjects(), before + 2);
  }
  EXPECT_EQ(liveGlObjects(), before);
}

TEST(EglErrors, NamedNotHex) {
  EXPECT_STREQ(eglErrorName(EGL_BAD_MATCH), "EGL_BAD_MATCH");
  EXPECT_STREQ(eglErrorName(EGL_BAD_ATTRIBUTE), "EGL_BAD_ATTRIBUTE");
  EXPECT_STREQ(eglErrorName(EGL_CONTEXT_LOST), "EGL_CONTEXT_LOST");
  EXPECT_STREQ(eglErrorName(0x1234), "EGL_UNKNOWN_ERROR");
}

TEST(GlErrors, NamedNotHex) {
  EXPECT_STREQ(glErrorName(GL_OUT_OF_MEMORY), "GL_OUT_OF_MEMORY");
  EXPECT_STREQ(framebufferStatusName(GL_FRAMEBUFFER_UNSUPPORTED), "GL_FRAMEBUFFER_UNSUPPORTED");
}

TEST(PlatformChoice, ParsesTheThreeNames) {
  PlatformChoice c;
  EXPECT_TRUE(parsePlatformChoice("auto", &c));
  EXPECT_EQ(c, PlatformChoice::kAuto);
  EXPECT_TRUE(parsePlatformChoice("osmesa", &c));
  EXPECT_EQ(c, PlatformChoice::kOsMesa);
  EXPECT_FALSE(parsePlatformChoice("glx", &c));
}

}  // namespace
}  // namespace skin
