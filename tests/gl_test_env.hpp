// One headless context per test binary, on the platform CTest asks for (SKIN_TEST_PLATFORM =
// egl | osmesa; see tests/CMakeLists.txt), so every GL test runs on both platforms.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "gl/capabilities.hpp"
#include "gl/gl.hpp"
#include "platform/gl_context.hpp"

namespace skin::test {

struct GlEnvironment {
  std::unique_ptr<GlContext> context;
  GlCapabilities caps;
  std::string skip_reason;
};

inline GlEnvironment& glEnvironment() {
  static GlEnvironment env = [] {
    GlEnvironment e;
    const char* requested = std::getenv("SKIN_TEST_PLATFORM");
    PlatformChoice choice = PlatformChoice::kEgl;
    if (requested && !parsePlatformChoice(requested, &choice)) choice = PlatformChoice::kEgl;
    if (choice == PlatformChoice::kOsMesa && !osmesaAvailable()) {
      e.skip_reason = "this build has no OSMesa platform";
      return e;
    }
    std::vector<std::string> attempts;
    e.context = createHeadlessContext(choice, &attempts);  // a failure here fails the test
    e.caps = detectCapabilities(*e.context);
    return e;
  }();
  return env;
}

// Fixture for tests that need a current context.
class GlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    GlEnvironment& env = glEnvironment();
    if (!env.skip_reason.empty()) GTEST_SKIP() << env.skip_reason;
    caps_ = &env.caps;
  }
  const GlCapabilities& caps() const { return *caps_; }

 private:
  const GlCapabilities* caps_ = nullptr;
};

}  // namespace skin::test
