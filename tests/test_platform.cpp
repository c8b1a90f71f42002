// The headless context: what each platform gives, and errors by name.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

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

TEST_F(PlatformTest, ResetNotificationIsReportedAndTheContextAgrees) {
  const GlContext& context = *test::glEnvironment().context;
  const std::string mechanism = context.resetNotificationMechanism();
  std::cout << "[ reset    ] " << context.platformName() << " on " << caps().renderer << ": "
            << mechanism << "\n";
  if (std::string(context.platformName()) == "osmesa") {
    EXPECT_FALSE(context.resetNotification());
    EXPECT_EQ(mechanism, "none: OSMesa has no reset notification");
    return;
  }
  // On, exactly when the mechanism names one; off says why (not offered, or refused by name).
  EXPECT_EQ(context.resetNotification(), mechanism.rfind("none: ", 0) != 0) << mechanism;
  if (!context.resetNotification()) {
    EXPECT_NE(mechanism.find(", plain context"), std::string::npos) << mechanism;
  }
  EXPECT_NE(context.detail().find("reset notification: " + mechanism), std::string::npos)
      << context.detail();
  // The GL side reports the strategy the context was created with, where it can be queried.
  if (GLAD_GL_KHR_robustness || GLAD_GL_EXT_robustness) {
    GLint strategy = 0;
    glGetIntegerv(GL_RESET_NOTIFICATION_STRATEGY_KHR, &strategy);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    std::cout << "[ reset    ] GL_RESET_NOTIFICATION_STRATEGY = 0x" << std::hex << strategy
              << std::dec << "\n";
    if (context.resetNotification()) {
      EXPECT_EQ(strategy, GL_LOSE_CONTEXT_ON_RESET_KHR);
    } else {
      EXPECT_EQ(strategy, GL_NO_RESET_NOTIFICATION_KHR);
    }
  }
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
