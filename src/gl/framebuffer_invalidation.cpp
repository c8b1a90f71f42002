#include "gl/framebuffer_invalidation.hpp"

#include <cstring>

namespace skin {

bool framebufferInvalidationSupported() {
  if (glad_glInvalidateFramebuffer == nullptr) return false;
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (version == nullptr) return false;
  if (std::strncmp(version, "OpenGL ES", 9) == 0) return true;  // core since GLES 3.0
  GLint major = 0;
  GLint minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  return major > 4 || (major == 4 && minor >= 3);
}

std::size_t invalidateFramebuffer(GLuint framebuffer, std::initializer_list<GLenum> attachments,
                                  std::size_t bytes) {
  if (attachments.size() == 0 || !framebufferInvalidationSupported()) return 0;
  GLint previous = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
  const bool rebind = static_cast<GLuint>(previous) != framebuffer;
  if (rebind) glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
  // An initializer_list's elements are contiguous, as the call needs.
  glInvalidateFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLsizei>(attachments.size()),
                          attachments.begin());
  if (rebind) glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(previous));
  return bytes;
}

}  // namespace skin
