#include "gl/objects.hpp"

#include <array>
#include <atomic>

namespace skin {
namespace {

std::array<std::atomic<int>, static_cast<int>(GlObjectKind::kCount)> g_live{};

template <typename Gen>
GLuint generate(Gen gen, const char* what) {
  GLuint name = 0;
  gen(1, &name);
  if (name == 0) checkGl(what);
  if (name == 0) throw GlError(std::string(what) + ": returned no name");
  return name;
}

}  // namespace

int liveGlObjects(GlObjectKind kind) {
  return g_live[static_cast<int>(kind)].load();
}
int liveGlObjects() {
  int total = 0;
  for (const auto& count : g_live) total += count.load();
  return total;
}
void noteGlObjectCreated(GlObjectKind kind) {
  ++g_live[static_cast<int>(kind)];
}
void noteGlObjectDeleted(GlObjectKind kind) {
  --g_live[static_cast<int>(kind)];
}

template <GlObjectKind Kind>
void GlName<Kind>::reset() {
  if (name_ == 0) return;
  switch (Kind) {
    case GlObjectKind::kTexture:
      glDeleteTextures(1, &name_);
      break;
    case GlObjectKind::kFramebuffer:
      glDeleteFramebuffers(1, &name_);
      break;
    case GlObjectKind::kRenderbuffer:
      glDeleteRenderbuffers(1, &name_);
      break;
    case GlObjectKind::kBuffer:
      glDeleteBuffers(1, &name_);
      break;
    case GlObjectKind::kVertexArray:
      glDeleteVertexArrays(1, &name_);
      break;
    case GlObjectKind::kQuery:
      glDeleteQueries(1, &name_);
      break;
    case GlObjectKind::kProgram:
      glDeleteProgram(name_);
      break;
    case GlObjectKind::kShader:
      glDeleteShader(name_);
      break;
    case GlObjectKind::kCount:
      break;
  }
  noteGlObjectDeleted(Kind);
  name_ = 0;
}

template class GlName<GlObjectKind::kTexture>;
template class GlName<GlObjectKind::kFramebuffer>;
template class GlName<GlObjectKind::kRenderbuffer>;
template class GlName<GlObjectKind::kBuffer>;
template class GlName<GlObjectKind::kVertexArray>;
template class GlName<GlObjectKind::kQuery>;
template class GlName<GlObjectKind::kProgram>;
template class GlName<GlObjectKind::kShader>;

TextureName genTexture() {
  return TextureName(generate(glGenTextures, "glGenTextures"));
}
FramebufferName genFramebuffer() {
  return FramebufferName(generate(glGenFramebuffers, "glGenFramebuffers"));
}
RenderbufferName genRenderbuffer() {
  return RenderbufferName(generate(glGenRenderbuffers, "glGenRenderbuffers"));
}
BufferName genBuffer() {
  return BufferName(generate(glGenBuffers, "glGenBuffers"));
}
VertexArrayName genVertexArray() {
  return VertexArrayName(generate(glGenVertexArrays, "glGenVertexArrays"));
}
QueryName genQuery() {
  return QueryName(generate(glGenQueries, "glGenQueries"));
}

namespace {

// Multisampled storage for the bound renderbuffer; false and the reason when it fails.
bool allocateSamples(GLenum internal_format, int samples, int width, int height,
                     const std::string& what, std::string* error) {
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, internal_format, width, height);
  const GLenum status = glGetError();
  if (status == GL_NO_ERROR) return true;
  *error = "glRenderbufferStorageMultisample(" + what + ", " + std::to_string(samples) +
           " samples, " + std::to_string(width) + "x" + std::to_string(height) +
           "): " + glErrorName(status);
  return false;
}

int bytesPerSample(GLenum color_format) {
  switch (color_format) {
    case GL_RGBA16F:
      return 8;
    case GL_RGBA32F:
      return 16;
    default:
      return 4;  // RGBA8, SRGB8_ALPHA8, RGB10_A2
  }
}

}  // namespace

MultisampleFramebuffer MultisampleFramebuffer::create(int width, int height, GLenum color_format,
                                                      int samples, const std::string& label,
                                                      std::string* error) {
  MultisampleFramebuffer ms;
  ms.width_ = width;
  ms.height_ = height;
  ms.label_ = label;
  ms.color_bytes_per_sample_ = bytesPerSample(color_format);
  ms.color_ = genRenderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, ms.color_.get());
  if (!allocateSamples(color_format, samples, width, height, label + " colour", error)) return {};
  GLint allocated = 0;
  glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &allocated);
  checkGl("glGetRenderbufferParameteriv(" + label + ", GL_RENDERBUFFER_SAMPLES)");
  ms.samples_ = allocated;
  ms.depth_ = genRenderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, ms.depth_.get());
  // The depth buffer must have the colour buffer's sample count, or the framebuffer is
  // incomplete (GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE): ask for what the colour got.
  if (!allocateSamples(GL_DEPTH_COMPONENT24, allocated, width, height, label + " depth", error)) {
    return {};
  }
  ms.framebuffer_ = genFramebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, ms.framebuffer_.get());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms.color_.get());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, ms.depth_.get());
  checkGl("glFramebufferRenderbuffer(" + label + ")");
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    *error = "glCheckFramebufferStatus(" + label + ", " + std::to_string(allocated) +
             " samples): " + framebufferStatusName(status);
    return {};
  }
  return ms;
}

void MultisampleFramebuffer::bindForDrawing() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glViewport(0, 0, width_, height_);
}

void MultisampleFramebuffer::resolveInto(GLuint draw_framebuffer) const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.get());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, draw_framebuffer);
  // A resolve must not scale: same rectangle, GL_NEAREST (GLES 3.0, 4.3.3).
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("glBlitFramebuffer(resolve of " + label_ + " into framebuffer " +
          std::to_string(draw_framebuffer) + ")");
}

std::size_t MultisampleFramebuffer::bytes() const {
  if (!framebuffer_) return 0;
  const std::size_t per_pixel = static_cast<std::size_t>(color_bytes_per_sample_) + 4;  // + depth
  return static_cast<std::size_t>(width_) * height_ * samples_ * per_pixel;
}

}  // namespace skin
