#include "gl/host_state.hpp"

#include <algorithm>

namespace skin {
namespace {

GLint getInt(GLenum name) {
  GLint value = 0;
  glGetIntegerv(name, &value);
  return value;
}

// glIs* is false for a name the host deleted since: binding it would raise GL_INVALID_OPERATION
// (framebuffers, vertex arrays), or silently create a new object (buffers, textures). Every
// glIs* entry point has this type.
GLuint liveOr0(GLint name, PFNGLISBUFFERPROC is_object) {
  const auto id = static_cast<GLuint>(name);
  return id != 0 && is_object(id) ? id : 0;
}

}  // namespace

const std::array<GLenum, 11>& hostStateEnables() {
  static const std::array<GLenum, 11> enables = {GL_DEPTH_TEST,
                                                 GL_BLEND,
                                                 GL_CULL_FACE,
                                                 GL_SCISSOR_TEST,
                                                 GL_STENCIL_TEST,
                                                 GL_POLYGON_OFFSET_FILL,
                                                 GL_SAMPLE_ALPHA_TO_COVERAGE,
                                                 GL_SAMPLE_COVERAGE,
                                                 GL_DITHER,
                                                 GL_RASTERIZER_DISCARD,
                                                 GL_PRIMITIVE_RESTART_FIXED_INDEX};
  return enables;
}

HostGlState HostGlState::capture() {
  HostGlState s;
  s.draw_framebuffer_ = getInt(GL_DRAW_FRAMEBUFFER_BINDING);
  s.read_framebuffer_ = getInt(GL_READ_FRAMEBUFFER_BINDING);
  s.renderbuffer_ = getInt(GL_RENDERBUFFER_BINDING);
  s.program_ = getInt(GL_CURRENT_PROGRAM);
  s.vertex_array_ = getInt(GL_VERTEX_ARRAY_BINDING);
  s.array_buffer_ = getInt(GL_ARRAY_BUFFER_BINDING);
  s.pixel_pack_buffer_ = getInt(GL_PIXEL_PACK_BUFFER_BINDING);
  s.pixel_unpack_buffer_ = getInt(GL_PIXEL_UNPACK_BUFFER_BINDING);
  s.uniform_buffer_ = getInt(GL_UNIFORM_BUFFER_BINDING);
  s.active_texture_ = getInt(GL_ACTIVE_TEXTURE);
  // Every unit a shader could sample: the module's passes use the first few, but which ones
  // is theirs to change, so the contract covers them all.
  const int units = std::clamp(getInt(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS), 0, 192);
  s.units_.resize(static_cast<std::size_t>(units));
  for (int i = 0; i < units; ++i) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + i));
    Unit& u = s.units_[static_cast<std::size_t>(i)];
    u.texture_2d = getInt(GL_TEXTURE_BINDING_2D);
    u.texture_3d = getInt(GL_TEXTURE_BINDING_3D);
    u.texture_2d_array = getInt(GL_TEXTURE_BINDING_2D_ARRAY);
    u.texture_cube = getInt(GL_TEXTURE_BINDING_CUBE_MAP);
    u.sampler = getInt(GL_SAMPLER_BINDING);
  }
  glActiveTexture(static_cast<GLenum>(s.active_texture_));
  glGetIntegerv(GL_VIEWPORT, s.viewport_.data());
  glGetIntegerv(GL_SCISSOR_BOX, s.scissor_box_.data());
  for (std::size_t i = 0; i < hostStateEnables().size(); ++i) {
    s.enables_[i] = glIsEnabled(hostStateEnables()[i]);
  }
  s.blend_src_rgb_ = getInt(GL_BLEND_SRC_RGB);
  s.blend_dst_rgb_ = getInt(GL_BLEND_DST_RGB);
  s.blend_src_alpha_ = getInt(GL_BLEND_SRC_ALPHA);
  s.blend_dst_alpha_ = getInt(GL_BLEND_DST_ALPHA);
  s.blend_equation_rgb_ = getInt(GL_BLEND_EQUATION_RGB);
  s.blend_equation_alpha_ = getInt(GL_BLEND_EQUATION_ALPHA);
  glGetFloatv(GL_BLEND_COLOR, s.blend_color_.data());
  glGetFloatv(GL_COLOR_CLEAR_VALUE, s.clear_color_.data());
  glGetBooleanv(GL_COLOR_WRITEMASK, s.color_mask_.data());
  glGetBooleanv(GL_DEPTH_WRITEMASK, &s.depth_mask_);
  s.stencil_writemask_ = getInt(GL_STENCIL_WRITEMASK);
  s.stencil_back_writemask_ = getInt(GL_STENCIL_BACK_WRITEMASK);
  s.depth_func_ = getInt(GL_DEPTH_FUNC);
  glGetFloatv(GL_DEPTH_RANGE, s.depth_range_.data());
  s.cull_face_mode_ = getInt(GL_CULL_FACE_MODE);
  s.front_face_ = getInt(GL_FRONT_FACE);
  glGetFloatv(GL_POLYGON_OFFSET_FACTOR, &s.polygon_offset_factor_);
  glGetFloatv(GL_POLYGON_OFFSET_UNITS, &s.polygon_offset_units_);
  glGetFloatv(GL_DEPTH_CLEAR_VALUE, &s.clear_depth_);
  s.clear_stencil_ = getInt(GL_STENCIL_CLEAR_VALUE);
  s.stencil_front_ = {getInt(GL_STENCIL_FUNC),
                      getInt(GL_STENCIL_REF),
                      getInt(GL_STENCIL_VALUE_MASK),
                      getInt(GL_STENCIL_FAIL),
                      getInt(GL_STENCIL_PASS_DEPTH_FAIL),
                      getInt(GL_STENCIL_PASS_DEPTH_PASS)};
  s.stencil_back_ = {getInt(GL_STENCIL_BACK_FUNC),
                     getInt(GL_STENCIL_BACK_REF),
                     getInt(GL_STENCIL_BACK_VALUE_MASK),
                     getInt(GL_STENCIL_BACK_FAIL),
                     getInt(GL_STENCIL_BACK_PASS_DEPTH_FAIL),
                     getInt(GL_STENCIL_BACK_PASS_DEPTH_PASS)};
  glGetFloatv(GL_LINE_WIDTH, &s.line_width_);
  s.pack_alignment_ = getInt(GL_PACK_ALIGNMENT);
  s.unpack_alignment_ = getInt(GL_UNPACK_ALIGNMENT);
  s.pack_row_length_ = getInt(GL_PACK_ROW_LENGTH);
  s.unpack_row_length_ = getInt(GL_UNPACK_ROW_LENGTH);
  return s;
}

void HostGlState::restore() const {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, liveOr0(draw_framebuffer_, glad_glIsFramebuffer));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, liveOr0(read_framebuffer_, glad_glIsFramebuffer));
  glBindRenderbuffer(GL_RENDERBUFFER, liveOr0(renderbuffer_, glad_glIsRenderbuffer));
  glUseProgram(liveOr0(program_, glad_glIsProgram));
  glBindVertexArray(liveOr0(vertex_array_, glad_glIsVertexArray));
  glBindBuffer(GL_ARRAY_BUFFER, liveOr0(array_buffer_, glad_glIsBuffer));
  glBindBuffer(GL_PIXEL_PACK_BUFFER, liveOr0(pixel_pack_buffer_, glad_glIsBuffer));
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, liveOr0(pixel_unpack_buffer_, glad_glIsBuffer));
  glBindBuffer(GL_UNIFORM_BUFFER, liveOr0(uniform_buffer_, glad_glIsBuffer));
  for (std::size_t i = 0; i < units_.size(); ++i) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + i));
    const Unit& u = units_[i];
    glBindTexture(GL_TEXTURE_2D, liveOr0(u.texture_2d, glad_glIsTexture));
    glBindTexture(GL_TEXTURE_3D, liveOr0(u.texture_3d, glad_glIsTexture));
    glBindTexture(GL_TEXTURE_2D_ARRAY, liveOr0(u.texture_2d_array, glad_glIsTexture));
    glBindTexture(GL_TEXTURE_CUBE_MAP, liveOr0(u.texture_cube, glad_glIsTexture));
    glBindSampler(static_cast<GLuint>(i), liveOr0(u.sampler, glad_glIsSampler));
  }
  glActiveTexture(static_cast<GLenum>(active_texture_));
  glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
  glScissor(scissor_box_[0], scissor_box_[1], scissor_box_[2], scissor_box_[3]);
  for (std::size_t i = 0; i < hostStateEnables().size(); ++i) {
    if (enables_[i]) {
      glEnable(hostStateEnables()[i]);
    } else {
      glDisable(hostStateEnables()[i]);
    }
  }
  glBlendFuncSeparate(static_cast<GLenum>(blend_src_rgb_), static_cast<GLenum>(blend_dst_rgb_),
                      static_cast<GLenum>(blend_src_alpha_), static_cast<GLenum>(blend_dst_alpha_));
  glBlendEquationSeparate(static_cast<GLenum>(blend_equation_rgb_),
                          static_cast<GLenum>(blend_equation_alpha_));
  glBlendColor(blend_color_[0], blend_color_[1], blend_color_[2], blend_color_[3]);
  glClearColor(clear_color_[0], clear_color_[1], clear_color_[2], clear_color_[3]);
  glColorMask(color_mask_[0], color_mask_[1], color_mask_[2], color_mask_[3]);
  glDepthMask(depth_mask_);
  glStencilMaskSeparate(GL_FRONT, static_cast<GLuint>(stencil_writemask_));
  glStencilMaskSeparate(GL_BACK, static_cast<GLuint>(stencil_back_writemask_));
  glDepthFunc(static_cast<GLenum>(depth_func_));
  glDepthRangef(depth_range_[0], depth_range_[1]);
  glCullFace(static_cast<GLenum>(cull_face_mode_));
  glFrontFace(static_cast<GLenum>(front_face_));
  glPolygonOffset(polygon_offset_factor_, polygon_offset_units_);
  glClearDepthf(clear_depth_);
  glClearStencil(clear_stencil_);
  glStencilFuncSeparate(GL_FRONT, static_cast<GLenum>(stencil_front_.func), stencil_front_.ref,
                        static_cast<GLuint>(stencil_front_.value_mask));
  glStencilFuncSeparate(GL_BACK, static_cast<GLenum>(stencil_back_.func), stencil_back_.ref,
                        static_cast<GLuint>(stencil_back_.value_mask));
  glStencilOpSeparate(GL_FRONT, static_cast<GLenum>(stencil_front_.fail),
                      static_cast<GLenum>(stencil_front_.pass_depth_fail),
                      static_cast<GLenum>(stencil_front_.pass_depth_pass));
  glStencilOpSeparate(GL_BACK, static_cast<GLenum>(stencil_back_.fail),
                      static_cast<GLenum>(stencil_back_.pass_depth_fail),
                      static_cast<GLenum>(stencil_back_.pass_depth_pass));
  glLineWidth(line_width_);
  glPixelStorei(GL_PACK_ALIGNMENT, pack_alignment_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, unpack_alignment_);
  glPixelStorei(GL_PACK_ROW_LENGTH, pack_row_length_);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, unpack_row_length_);
}

void HostGlState::resetToDefaults() {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glUseProgram(0);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  const int units = std::clamp(getInt(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS), 0, 192);
  for (int i = 0; i < units; ++i) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + i));
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindTexture(GL_TEXTURE_3D, 0);
    glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
    glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
    glBindSampler(static_cast<GLuint>(i), 0);
  }
  glActiveTexture(GL_TEXTURE0);
  for (GLenum capability : hostStateEnables()) {
    if (capability == GL_DITHER) {
      glEnable(capability);
    } else {
      glDisable(capability);
    }
  }
  glBlendFuncSeparate(GL_ONE, GL_ZERO, GL_ONE, GL_ZERO);
  glBlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
  glBlendColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(~0u);
  glDepthFunc(GL_LESS);
  glDepthRangef(0.0f, 1.0f);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glPolygonOffset(0.0f, 0.0f);
  glClearDepthf(1.0f);
  glClearStencil(0);
  glStencilFunc(GL_ALWAYS, 0, ~0u);
  glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  glLineWidth(1.0f);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
}

}  // namespace skin
