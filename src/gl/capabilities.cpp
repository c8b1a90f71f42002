#include "gl/capabilities.hpp"

#include <cstring>

#include "gl/gl.hpp"

namespace skin {
namespace {

std::string glString(GLenum name) {
  const auto* text = reinterpret_cast<const char*>(glGetString(name));
  return text ? text : "";
}

bool hasGlExtension(const char* name) {
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    const auto* ext = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, i));
    if (ext && std::strcmp(ext, name) == 0) return true;
  }
  return false;
}

}  // namespace

GlCapabilities detectCapabilities(const GlProcAddress& proc_address) {
  GlCapabilities caps;
  caps.version = glString(GL_VERSION);
  caps.renderer = glString(GL_RENDERER);
  caps.vendor = glString(GL_VENDOR);
  caps.shading_language = glString(GL_SHADING_LANGUAGE_VERSION);
  caps.is_gles = caps.version.rfind("OpenGL ES", 0) == 0;
  glGetIntegerv(GL_MAJOR_VERSION, &caps.major);
  glGetIntegerv(GL_MINOR_VERSION, &caps.minor);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &caps.max_texture_size);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &caps.max_renderbuffer_size);
  glGetError();  // an old driver may not know GL_MAJOR_VERSION; the string is enough

  if (caps.is_gles) {
    caps.half_float_render_targets =
        GLAD_GL_EXT_color_buffer_half_float || GLAD_GL_EXT_color_buffer_float;
    caps.timer_query = GLAD_GL_EXT_disjoint_timer_query && glad_glGetQueryObjectui64vEXT;
    caps.timer_query_disjoint = caps.timer_query;
  } else {
    caps.half_float_render_targets = true;  // core since GL 3.0
    // Desktop GL names the 64-bit query read without the EXT suffix (core in 3.3).
    auto core_read =
        reinterpret_cast<PFNGLGETQUERYOBJECTUI64VEXTPROC>(proc_address("glGetQueryObjectui64v"));
    const bool core_timer = (caps.major > 3 || (caps.major == 3 && caps.minor >= 3)) ||
                            hasGlExtension("GL_ARB_timer_query");
    if (core_timer && core_read) {
      glad_glGetQueryObjectui64vEXT = core_read;
      caps.timer_query = true;
      caps.timer_query_disjoint = false;
    }
  }
  return caps;
}

}  // namespace skin
