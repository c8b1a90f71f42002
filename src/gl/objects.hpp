// Move-only owners of GL object names. Nothing outside src/gl calls glGen*/glDelete*; the
// live counts let tests prove that nothing leaks across frames or preset switches.
#pragma once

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

}  // namespace skin
