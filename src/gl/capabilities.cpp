#include "gl/capabilities.hpp"

#include <algorithm>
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

// The sample counts of RGBA8 renderbuffers, ascending; empty when the context has no MSAA.
std::vector<int> rgba8SampleCounts(int max_samples) {
  std::vector<int> counts;
  if (max_samples < 2) return counts;
  GLint count = 0;
  if (glad_glGetInternalformativ) {
    glGetInternalformativ(GL_RENDERBUFFER, GL_RGBA8, GL_NUM_SAMPLE_COUNTS, 1, &count);
    if (glGetError() != GL_NO_ERROR) count = 0;
  }
  if (count > 0) {
    std::vector<GLint> samples(static_cast<std::size_t>(count), 0);
    glGetInternalformativ(GL_RENDERBUFFER, GL_RGBA8, GL_SAMPLES, count, samples.data());
    if (glGetError() == GL_NO_ERROR) {
      for (GLint s : samples) {
        if (s >= 2 && s <= max_samples) counts.push_back(s);
      }
      std::sort(counts.begin(), counts.end());
      counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
      return counts;
    }
  }
  // No format query (a desktop context before GL 4.2): GL_MAX_SAMPLES holds for every
  // colour-renderable format, and powers of two up to it are what drivers offer.
  for (int s = 2; s <= max_samples; s *= 2) counts.push_back(s);
  return counts;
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
  glGetIntegerv(GL_MAX_SAMPLES, &caps.max_samples);
  if (glGetError() != GL_NO_ERROR) caps.max_samples = 0;
  caps.rgba8_sample_counts = rgba8SampleCounts(caps.max_samples);

  if (caps.is_gles) {
    caps.half_float_render_targets =
        GLAD_GL_EXT_color_buffer_half_float || GLAD_GL_EXT_color_buffer_float;
    caps.float_render_targets = GLAD_GL_EXT_color_buffer_float;
    caps.timer_query = GLAD_GL_EXT_disjoint_timer_query && glad_glGetQueryObjectui64vEXT;
    caps.timer_query_disjoint = caps.timer_query;
  } else {
    caps.half_float_render_targets = true;  // core since GL 3.0
    caps.float_render_targets = true;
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
