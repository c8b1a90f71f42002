// What the live context can do, read once after it is made current.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace skin {

struct GlCapabilities {
  bool is_gles = true;  // false on OSMesa's desktop core profile
  int major = 0;
  int minor = 0;
  std::string version;
  std::string renderer;
  std::string vendor;
  std::string shading_language;
  int max_texture_size = 0;
  int max_renderbuffer_size = 0;
  // Float colour attachments: EXT_color_buffer_half_float / EXT_color_buffer_float on GLES,
  // core on desktop GL.
  bool half_float_render_targets = false;
  // 32-bit float colour attachments: EXT_color_buffer_float on GLES, core on desktop GL.
  bool float_render_targets = false;
  // GPU timer queries: EXT_disjoint_timer_query on GLES, core (ARB_timer_query) on GL >= 3.3.
  bool timer_query = false;
  bool timer_query_disjoint = false;  // GL_GPU_DISJOINT_EXT must be checked
  // Multisampled renderbuffers (GLES 3.0 core): GL_MAX_SAMPLES, and the sample counts an RGBA8
  // colour renderbuffer (the final image's format) supports, ascending, each in
  // 2..max_samples. The counts come from glGetInternalformativ(GL_SAMPLES); a driver may
  // support fewer than GL_MAX_SAMPLES suggests (llvmpipe: 4 only, not 2).
  int max_samples = 0;
  std::vector<int> rgba8_sample_counts;
};

// The platform's entry-point lookup (eglGetProcAddress, OSMesaGetProcAddress): this layer takes
// it as a function so it needs no platform header.
using GlProcAddress = std::function<void*(const char* name)>;

// Reads the capabilities and, where the timer query comes from desktop GL core rather than
// the GLES extension, routes the EXT entry points to their core equivalents (looked up through
// `proc_address`).
GlCapabilities detectCapabilities(const GlProcAddress& proc_address);

}  // namespace skin
