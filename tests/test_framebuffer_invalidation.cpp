// invalidateFramebuffer: made on both platforms (GLES 3 core on EGL, GL 4.5 core on OSMesa),
// leaves the caller's bindings alone, and never breaks a later pass: an invalidated colour or
// depth attachment cleared or drawn over again reads back exactly what was drawn.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "gl/framebuffer_invalidation.hpp"
#include "gl/objects.hpp"
#include "gl/program.hpp"
#include "gl/texture.hpp"
#include "gl_test_env.hpp"

namespace skin {
namespace {

constexpr int kSize = 8;

class FramebufferInvalidationTest : public test::GlTest {};

GLint binding(GLenum which) {
  GLint name = 0;
  glGetIntegerv(which, &name);
  return name;
}

// A full-viewport triangle (fullscreen.vert: window depth 0) of one uniform colour, through
// texture_view.frag sampling a 1x1 texture of that colour.
class FlatDraw {
 public:
  FlatDraw() : program_("fullscreen.vert", "texture_view.frag"), vao_(genVertexArray()) {}
  void draw(const std::uint8_t rgba[4]) const {
    const Texture2D colour(1, 1, formats::kRgba8, rgba, {GL_NEAREST, GL_NEAREST}, "flat colour");
    program_.use();
    colour.bind(0);
    program_.set("u_texture", 0);
    program_.set("u_single_channel", 0);
    program_.set("u_target_size", glm::vec2(kSize, kSize));
    glBindVertexArray(vao_.get());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  }

 private:
  Program program_;
  VertexArrayName vao_;
};

void expectEverywhere(const RenderTarget& target, const std::uint8_t rgba[4]) {
  const std::vector<std::uint8_t> texels = target.readRgba8();
  ASSERT_EQ(texels.size(), static_cast<std::size_t>(kSize * kSize * 4));
  int wrong = 0;
  for (std::size_t i = 0; i < texels.size(); ++i) {
    if (texels[i] != rgba[i % 4] && wrong++ < 3)
      ADD_FAILURE() << "texel " << i / 4 << " channel " << i % 4 << ": " << int(texels[i])
                    << " != " << int(rgba[i % 4]);
  }
  EXPECT_EQ(wrong, 0);
}

TEST_F(FramebufferInvalidationTest, IsMadeOnThisContextAndReturnsTheBytes) {
  // Both of our platforms have it (GLES 3.0 core; desktop GL 4.3+): 0 here would mean the
  // loader did not fetch the entry point.
  EXPECT_TRUE(framebufferInvalidationSupported()) << caps().version;
  const RenderTarget target(kSize, kSize, formats::kRgba8, DepthAttachment::kRenderbuffer24,
                            "invalidated");
  EXPECT_EQ(invalidateFramebuffer(target.framebuffer(), {GL_COLOR_ATTACHMENT0, GL_DEPTH_ATTACHMENT},
                                  12345),
            12345u);
  EXPECT_EQ(invalidateFramebuffer(target.framebuffer(), {}, 99), 0u);  // nothing to invalidate
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_F(FramebufferInvalidationTest, LeavesTheCallersBindingsAlone) {
  const RenderTarget invalidated(kSize, kSize, formats::kRgba8, DepthAttachment::kNone, "a");
  const RenderTarget drawn(kSize, kSize, formats::kRgba8, DepthAttachment::kNone, "b");
  const RenderTarget read(kSize, kSize, formats::kRgba8, DepthAttachment::kNone, "c");
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, drawn.framebuffer());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, read.framebuffer());
  invalidateFramebuffer(invalidated.framebuffer(), {GL_COLOR_ATTACHMENT0}, 1);
  EXPECT_EQ(binding(GL_DRAW_FRAMEBUFFER_BINDING), static_cast<GLint>(drawn.framebuffer()));
  EXPECT_EQ(binding(GL_READ_FRAMEBUFFER_BINDING), static_cast<GLint>(read.framebuffer()));
  // The bound one itself, as a pass finishing its own target does.
  invalidateFramebuffer(drawn.framebuffer(), {GL_COLOR_ATTACHMENT0}, 1);
  EXPECT_EQ(binding(GL_DRAW_FRAMEBUFFER_BINDING), static_cast<GLint>(drawn.framebuffer()));
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_F(FramebufferInvalidationTest, InvalidatedColourIsClearedAndRedrawnCorrectly) {
  const RenderTarget target(kSize, kSize, formats::kRgba8, DepthAttachment::kNone, "colour");
  const FlatDraw flat;
  const std::uint8_t red[4] = {255, 0, 0, 255};
  const std::uint8_t grey[4] = {51, 102, 153, 204};
  const std::uint8_t green[4] = {0, 255, 0, 255};
  target.bindForDrawing();
  flat.draw(red);
  expectEverywhere(target, red);

  // Cleared after invalidation.
  ASSERT_GT(invalidateFramebuffer(target.framebuffer(), {GL_COLOR_ATTACHMENT0}, 1), 0u);
  target.bindForDrawing();
  glClearColor(grey[0] / 255.0f, grey[1] / 255.0f, grey[2] / 255.0f, grey[3] / 255.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  expectEverywhere(target, grey);

  // Drawn over without a clear (a full-screen pass that writes every texel).
  ASSERT_GT(invalidateFramebuffer(target.framebuffer(), {GL_COLOR_ATTACHMENT0}, 1), 0u);
  target.bindForDrawing();
  flat.draw(green);
  expectEverywhere(target, green);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("colour after invalidation");
}

// The depth test after an invalidated depth buffer is cleared sees the cleared value: cleared to
// 1 the draw (at window depth 0) passes LESS; cleared to 0 it fails and the colour stays.
TEST_F(FramebufferInvalidationTest, InvalidatedDepthIsClearedAndTestedCorrectly) {
  const RenderTarget target(kSize, kSize, formats::kRgba8, DepthAttachment::kRenderbuffer24,
                            "colour and depth");
  const FlatDraw flat;
  const std::uint8_t black[4] = {0, 0, 0, 255};
  const std::uint8_t blue[4] = {0, 0, 255, 255};
  const std::uint8_t white[4] = {255, 255, 255, 255};
  target.bindForDrawing();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearColor(0, 0, 0, 1);
  glClearDepthf(1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  flat.draw(blue);
  expectEverywhere(target, blue);

  ASSERT_GT(
      invalidateFramebuffer(target.framebuffer(), {GL_COLOR_ATTACHMENT0, GL_DEPTH_ATTACHMENT}, 1),
      0u);
  target.bindForDrawing();
  glClearDepthf(0.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  flat.draw(white);  // 0 < 0 fails everywhere
  expectEverywhere(target, black);

  ASSERT_GT(invalidateFramebuffer(target.framebuffer(), {GL_DEPTH_ATTACHMENT}, 1), 0u);
  target.bindForDrawing();
  glClearDepthf(1.0f);
  glClear(GL_DEPTH_BUFFER_BIT);
  flat.draw(white);
  expectEverywhere(target, white);

  glDisable(GL_DEPTH_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("depth after invalidation");
}

}  // namespace
}  // namespace skin
