// The public API (include/skin/skin.hpp) as a host program uses it, linked against the built
// libskin-es (skin-es::skin), not the layers: this binary also links the layers' own glad
// (through gl_test_env.hpp's context), so the link itself fails if the library exported its
// loader. The host's GL calls here go through that second loader, as a host's own glad would.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "gl_test_env.hpp"
#include "skin/skin.hpp"

namespace {

using skin::test::GlTest;

void* hostProcAddress(const char* name) {
  return skin::test::glEnvironment().context->procAddress(name);
}

skin::api::RendererOptions options(const std::string& preset = "") {
  skin::api::RendererOptions o;
  o.board = "generic-mesa";
  o.preset = preset;
  o.get_proc_address = hostProcAddress;
  return o;
}

// A host framebuffer: RGBA8 colour, as a kiosk's or a video player's offscreen target.
struct HostFramebuffer {
  GLuint framebuffer = 0, color = 0;
  int width = 0, height = 0;
  HostFramebuffer(int w, int h) : width(w), height(h) {
    glGenTextures(1, &color);
    glBindTexture(GL_TEXTURE_2D, color);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, w, h);
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
    EXPECT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  ~HostFramebuffer() {
    glDeleteFramebuffers(1, &framebuffer);
    glDeleteTextures(1, &color);
  }
  // Rows bottom-up, as GL stores them.
  std::vector<std::uint8_t> read() const {
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * 4);
    GLint previous = 0;
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous));
    return pixels;
  }
};

void clearHost(const HostFramebuffer& host, float r, float g, float b) {
  glBindFramebuffer(GL_FRAMEBUFFER, host.framebuffer);
  glViewport(0, 0, host.width, host.height);
  glClearColor(r, g, b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

class ApiTest : public GlTest {};

TEST_F(ApiTest, DrawsTheHeadIntoTheHostsRectangleAndLeavesTheRestAlone) {
  const skin::api::Scene head = skin::api::Scene::builtinHead();
  skin::api::Renderer renderer(head, options("low"));
  HostFramebuffer host(200, 150);
  clearHost(host, 0.25f, 0.5f, 0.75f);  // 64, 128, 191 in RGBA8
  const skin::api::FrameTarget rect{host.framebuffer, 24, 14, 160, 120};
  const skin::api::FrameStats& stats = renderer.render(rect);
  EXPECT_EQ(stats.frame, 0);
  EXPECT_EQ(stats.preset, "low");
  EXPECT_FALSE(stats.passes.empty());
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));

  const std::vector<std::uint8_t> pixels = host.read();
  const std::vector<std::uint8_t> image = renderer.lastImageRgba8();  // top row first
  ASSERT_EQ(image.size(), std::size_t{160} * 120 * 4);
  int outside_wrong = 0, inside_wrong = 0, head_pixels = 0;
  for (int y = 0; y < host.height; ++y) {
    for (int x = 0; x < host.width; ++x) {
      const std::uint8_t* p = &pixels[(static_cast<std::size_t>(y) * host.width + x) * 4];
      const bool inside = x >= 24 && x < 184 && y >= 14 && y < 134;
      if (!inside) {
        outside_wrong += !(p[0] == 64 && p[1] == 128 && p[2] == 191);
        continue;
      }
      const int ix = x - 24, iy = 119 - (y - 14);  // the image is top-down
      const std::uint8_t* q = &image[(static_cast<std::size_t>(iy) * 160 + ix) * 4];
      inside_wrong += !(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]);
      head_pixels += q[0] > 60;  // skin is far brighter in red than the dark background
    }
  }
  EXPECT_EQ(outside_wrong, 0) << "the host's pixels outside the rectangle changed";
  EXPECT_EQ(inside_wrong, 0) << "the rectangle differs from the module's own image";
  EXPECT_GT(head_pixels, 160 * 120 / 10) << "no head in the rectangle";
}

TEST_F(ApiTest, TheHostsStateDoesNotChangeTheImage) {
  // The same frame with GL's defaults and with a host that left everything set otherwise
  // (blend on, colour writes off, depth test GREATER, ...): the module resets what it relies on.
  const skin::api::Scene head = skin::api::Scene::builtinHead();
  skin::api::Renderer renderer(head, options("low"));
  HostFramebuffer host(96, 72);
  clearHost(host, 0.0f, 0.0f, 0.0f);
  renderer.render({host.framebuffer, 0, 0, 96, 72});
  const std::vector<std::uint8_t> plain = host.read();

  clearHost(host, 0.0f, 0.0f, 0.0f);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_FRONT_AND_BACK);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, 1, 1);
  glColorMask(GL_FALSE, GL_TRUE, GL_FALSE, GL_TRUE);
  glDepthMask(GL_FALSE);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(4.0f, 4.0f);
  glPixelStorei(GL_PACK_ALIGNMENT, 8);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  renderer.render({host.framebuffer, 0, 0, 96, 72});
  glDisable(GL_SCISSOR_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  const std::vector<std::uint8_t> hostile = host.read();
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glDepthMask(GL_TRUE);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(0.0f, 0.0f);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  EXPECT_TRUE(plain == hostile) << "the host's GL state leaked into the module's frame";
}

TEST_F(ApiTest, BadInputIsABadInputErrorInOneLine) {
  const skin::api::Scene head = skin::api::Scene::builtinHead();
  auto kindOf = [](auto&& call) {
    try {
      call();
    } catch (const skin::api::Error& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      return e.kind();
    }
    ADD_FAILURE() << "no error";
    return skin::api::Error::Kind::kGl;
  };
  using Kind = skin::api::Error::Kind;
  EXPECT_EQ(kindOf([&] {
              skin::api::RendererOptions o = options();
              o.board = "no-such-board";
              skin::api::Renderer r(head, o);
            }),
            Kind::kBadInput);
  EXPECT_EQ(kindOf([&] { skin::api::Renderer r(head, options("ultra")); }), Kind::kBadInput);
  EXPECT_EQ(kindOf([] { skin::api::Scene::load("/nonexistent/head.glb"); }), Kind::kBadInput);
  skin::api::Renderer renderer(head, options());
  EXPECT_EQ(kindOf([&] { renderer.setPreset("ultra"); }), Kind::kBadInput);
  EXPECT_EQ(kindOf([&] { renderer.render({0, 0, 0, 0, 10}); }), Kind::kBadInput);
}

TEST_F(ApiTest, SwitchingPresetTakesEffectOnTheNextFrame) {
  const skin::api::Scene head = skin::api::Scene::builtinHead();
  skin::api::Renderer renderer(head, options("low"));
  EXPECT_EQ(renderer.presets(), (std::vector<std::string>{"low", "medium", "high"}));
  HostFramebuffer host(64, 48);
  auto blurPasses = [](const skin::api::FrameStats& stats) {
    return std::count_if(stats.passes.begin(), stats.passes.end(),
                         [](const skin::api::PassTime& p) { return p.pass.rfind("blur", 0) == 0; });
  };
  const skin::api::FrameStats low = renderer.render({host.framebuffer, 0, 0, 64, 48});
  EXPECT_EQ(low.preset, "low");
  renderer.setPreset("high");
  EXPECT_EQ(renderer.preset(), "high");
  const skin::api::FrameStats& high = renderer.render({host.framebuffer, 0, 0, 64, 48});
  EXPECT_EQ(high.preset, "high");
  EXPECT_EQ(high.frame, 1);
  EXPECT_GT(blurPasses(high), blurPasses(low)) << "high blurs in more passes than low";
}

TEST_F(ApiTest, AnErrorTheHostLeftPendingIsReportedAsTheHostsAndCleared) {
  const skin::api::Scene head = skin::api::Scene::builtinHead();
  skin::api::Renderer renderer(head, options("low"));
  HostFramebuffer host(32, 24);
  glBindTexture(GL_TEXTURE_2D, 0);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, 12345);  // GL_INVALID_ENUM
  try {
    renderer.render({host.framebuffer, 0, 0, 32, 24});
    ADD_FAILURE() << "the pending error was not reported";
  } catch (const skin::api::Error& e) {
    EXPECT_EQ(e.kind(), skin::api::Error::Kind::kGl);
    EXPECT_NE(std::string(e.what()).find("the host left GL_INVALID_ENUM"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  EXPECT_NO_THROW(renderer.render({host.framebuffer, 0, 0, 32, 24}));
}

TEST(ApiVersion, TheLibraryIsTheHeadersVersion) {
  EXPECT_STREQ(skin::api::versionString(), SKIN_ES_VERSION);
}

}  // namespace
