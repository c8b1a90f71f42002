// The one place that includes the GL loader, plus GL error handling.
#pragma once

#include <glad/gles2.h>

#include <stdexcept>
#include <string>

namespace skin {

class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

const char* glErrorName(GLenum error);
const char* framebufferStatusName(GLenum status);

// Throws GlError "<what>: GL_OUT_OF_MEMORY" when the GL error flag is set; clears all flags.
void checkGl(const char* what);
inline void checkGl(const std::string& what) {
  checkGl(what.c_str());
}

}  // namespace skin
