// The GL state a host program owns around an embedded frame: captured before the module draws
// and put back after, so the host's own rendering goes on as if nothing ran in between. The
// list is the contract include/skin/skin.hpp (Renderer::render) writes down; tests/
// test_api_gl_state.cpp sets every item to a value no default has and reads it back.
#pragma once

#include <array>
#include <vector>

#include "gl/gl.hpp"

namespace skin {

class HostGlState {
 public:
  // Reads the state of the current context (glGet only: no draw, no flush).
  static HostGlState capture();
  // Puts it back. Objects the host deleted in between are not re-created: a binding to a name
  // that is no longer an object is restored as 0 (binding a deleted name is an error).
  void restore() const;
  // Puts every item of the list at GL's initial value (bindings 0, enables off but dither,
  // blend ONE/ZERO, masks on, ...): what the module's passes assume of state they do not set.
  // The viewport and scissor box are left alone (every pass sets its own viewport).
  static void resetToDefaults();

 private:
  struct Unit {
    GLint texture_2d = 0, texture_3d = 0, texture_2d_array = 0, texture_cube = 0, sampler = 0;
  };
  GLint draw_framebuffer_ = 0, read_framebuffer_ = 0, renderbuffer_ = 0, program_ = 0;
  GLint vertex_array_ = 0, array_buffer_ = 0, pixel_pack_buffer_ = 0, pixel_unpack_buffer_ = 0;
  GLint uniform_buffer_ = 0, active_texture_ = GL_TEXTURE0;
  std::vector<Unit> units_;
  std::array<GLint, 4> viewport_{}, scissor_box_{};
  std::array<GLboolean, 11> enables_{};
  GLint blend_src_rgb_ = 0, blend_dst_rgb_ = 0, blend_src_alpha_ = 0, blend_dst_alpha_ = 0;
  GLint blend_equation_rgb_ = 0, blend_equation_alpha_ = 0;
  std::array<GLfloat, 4> blend_color_{}, clear_color_{};
  std::array<GLboolean, 4> color_mask_{};
  GLboolean depth_mask_ = GL_TRUE;
  GLint stencil_writemask_ = 0, stencil_back_writemask_ = 0;
  GLint depth_func_ = GL_LESS;
  std::array<GLfloat, 2> depth_range_{};
  GLint cull_face_mode_ = GL_BACK, front_face_ = GL_CCW;
  GLfloat polygon_offset_factor_ = 0.0f, polygon_offset_units_ = 0.0f;
  GLfloat clear_depth_ = 1.0f;
  GLint clear_stencil_ = 0;
  struct StencilFace {
    GLint func = GL_ALWAYS, ref = 0, value_mask = 0, fail = GL_KEEP, pass_depth_fail = GL_KEEP,
          pass_depth_pass = GL_KEEP;
  };
  StencilFace stencil_front_, stencil_back_;
  GLfloat line_width_ = 1.0f;
  GLint pack_alignment_ = 4, unpack_alignment_ = 4, pack_row_length_ = 0, unpack_row_length_ = 0;
};

// The capabilities HostGlState saves, in its order (for the tests that check the contract).
const std::array<GLenum, 11>& hostStateEnables();

}  // namespace skin
