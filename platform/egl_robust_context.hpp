// A GLES 3.0 context that reports GPU resets where the driver can: the headless EGL path
// (egl_context.cpp) creates its context with this, and so can the KMS output.
#pragma once

#include <EGL/egl.h>

#include <string>

namespace skin {

struct EglContextResult {
  EGLContext context = EGL_NO_CONTEXT;
  // Created with "lose context on reset", so glGetGraphicsResetStatus can see a reset.
  bool reset_notification = false;
  // How, or why not: "EGL_EXT_create_context_robustness, lose context on reset", or
  // "none: EGL_EXT_create_context_robustness not offered (EGL 1.4)".
  std::string mechanism;
  // When context is EGL_NO_CONTEXT: the failing call and the error by name.
  std::string error;
};

// Tries, in order: the EXT reset-notification attribute when the display lists
// EGL_EXT_create_context_robustness; the EGL 1.5 core attribute when the display is 1.5 or
// later; then a plain context. Each try asks for GLES 3.0 by EGL_CONTEXT_MAJOR_VERSION and, if
// that is refused with EGL_BAD_ATTRIBUTE (EGL 1.4), by EGL_CONTEXT_CLIENT_VERSION. `display`
// must be initialized (version `egl_major`.`egl_minor`) with EGL_OPENGL_ES_API bound.
EglContextResult createGles3Context(EGLDisplay display, EGLConfig config, EGLint egl_major,
                                    EGLint egl_minor);

}  // namespace skin
