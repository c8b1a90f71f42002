// Move-only owners of GL object names. Nothing outside src/gl calls glGen*/glDelete*; the
// live counts let tests prove that nothing leaks across frames or preset switches.
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include "gl/gl.hpp"

namespace skin {

enum class GlObjectKind {
  kTexture,
  kFramebuffer,
  kRenderbuffer,
  kBuffer,
  kVertexArray,
  kQuery,
  kProgram,
  kShader,
  kCount
};

int liveGlObjects(GlObjectKind kind);
int liveGlObjects();  // all kinds
void noteGlObjectCreated(GlObjectKind kind);
void noteGlObjectDeleted(GlObjectKind kind);

template <GlObjectKind Kind>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint name) : name_(name) {
    if (name_ != 0) noteGlObjectCreated(Kind);
  }
  ~GlName() { reset(); }
  GlName(GlName&& other) noexcept : name_(std::exchange(other.name_, 0)) {}
  GlName& operator=(GlName&& other) noexcept {
    if (this != &other) {
      reset();
      name_ = std::exchange(other.name_, 0);
    }
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;

  GLuint get() const { return name_; }
  explicit operator bool() const { return name_ != 0; }
  void reset();

 private:
  GLuint name_ = 0;
};

using TextureName = GlName<GlObjectKind::kTexture>;
using FramebufferName = GlName<GlObjectKind::kFramebuffer>;
using RenderbufferName = GlName<GlObjectKind::kRenderbuffer>;
using BufferName = GlName<GlObjectKind::kBuffer>;
using VertexArrayName = GlName<GlObjectKind::kVertexArray>;
using QueryName = GlName<GlObjectKind::kQuery>;
using ProgramName = GlName<GlObjectKind::kProgram>;
using ShaderName = GlName<GlObjectKind::kShader>;

TextureName genTexture();
FramebufferName genFramebuffer();
RenderbufferName genRenderbuffer();
BufferName genBuffer();
VertexArrayName genVertexArray();
QueryName genQuery();

// A framebuffer of multisampled colour and depth renderbuffers, resolved by a blit into a
// single-sample framebuffer: GLES 3.0 cannot sample a multisampled image, so what is read
// back, shown or sampled is the resolved copy. On tilers (Mali, V3D, Vivante, PowerVR) the
// samples live in tile memory and the resolve happens as the tile is written out.
class MultisampleFramebuffer {
 public:
  MultisampleFramebuffer() = default;
  // Colour renderbuffer of `color_format` and a 24-bit depth renderbuffer, both with
  // `samples` samples. Returns an empty object and the reason in `*error` (the call and the
  // GL error or framebuffer status by name) when the context cannot make one, so the caller
  // can fall back to single-sampling.
  static MultisampleFramebuffer create(int width, int height, GLenum color_format, int samples,
                                       const std::string& label, std::string* error);

  void bindForDrawing() const;  // framebuffer + viewport
  // Resolves the colour samples into `draw_framebuffer` (single-sample, the same size and
  // format) with glBlitFramebuffer; throws GlError naming the call when it fails.
  void resolveInto(GLuint draw_framebuffer) const;
  GLuint framebuffer() const { return framebuffer_.get(); }
  // As the driver allocated them (GL_RENDERBUFFER_SAMPLES): at least what was asked for.
  int samples() const { return samples_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t bytes() const;
  explicit operator bool() const { return static_cast<bool>(framebuffer_); }

 private:
  RenderbufferName color_;
  RenderbufferName depth_;
  FramebufferName framebuffer_;
  int width_ = 0;
  int height_ = 0;
  int samples_ = 0;
  int color_bytes_per_sample_ = 4;
  std::string label_;
};

}  // namespace skin
