// The GL state contract of skin::api::Renderer::render() (include/skin/skin.hpp): a host sets
// every item the contract lists to a value no default has, renders a frame, and reads each
// back. The reads here are the test's own glGet calls, not the library's HostGlState.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "gl_test_env.hpp"
#include "skin/skin.hpp"

namespace {

void* hostProcAddress(const char* name) {
  return skin::test::glEnvironment().context->procAddress(name);
}

// Every item as name -> values, so a mismatch names what changed.
using StateDump = std::map<std::string, std::vector<double>>;

StateDump readState(int units) {
  StateDump s;
  auto ints = [&](const char* name, GLenum e, int n = 1) {
    std::vector<GLint> v(static_cast<std::size_t>(n));
    glGetIntegerv(e, v.data());
    s[name] = std::vector<double>(v.begin(), v.end());
  };
  auto floats = [&](const char* name, GLenum e, int n = 1) {
    std::vector<GLfloat> v(static_cast<std::size_t>(n));
    glGetFloatv(e, v.data());
    s[name] = std::vector<double>(v.begin(), v.end());
  };
  auto bools = [&](const char* name, GLenum e, int n = 1) {
    std::vector<GLboolean> v(static_cast<std::size_t>(n));
    glGetBooleanv(e, v.data());
    s[name] = std::vector<double>(v.begin(), v.end());
  };
  ints("draw_framebuffer", GL_DRAW_FRAMEBUFFER_BINDING);
  ints("read_framebuffer", GL_READ_FRAMEBUFFER_BINDING);
  ints("renderbuffer", GL_RENDERBUFFER_BINDING);
  ints("program", GL_CURRENT_PROGRAM);
  ints("vertex_array", GL_VERTEX_ARRAY_BINDING);
  ints("element_array_buffer", GL_ELEMENT_ARRAY_BUFFER_BINDING);
  ints("array_buffer", GL_ARRAY_BUFFER_BINDING);
  ints("pixel_pack_buffer", GL_PIXEL_PACK_BUFFER_BINDING);
  ints("pixel_unpack_buffer", GL_PIXEL_UNPACK_BUFFER_BINDING);
  ints("uniform_buffer", GL_UNIFORM_BUFFER_BINDING);
  ints("active_texture", GL_ACTIVE_TEXTURE);
  GLint active = 0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  for (int u = 0; u < units; ++u) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + u));
    const std::string unit = "unit" + std::to_string(u) + ".";
    ints((unit + "2d").c_str(), GL_TEXTURE_BINDING_2D);
    ints((unit + "3d").c_str(), GL_TEXTURE_BINDING_3D);
    ints((unit + "2d_array").c_str(), GL_TEXTURE_BINDING_2D_ARRAY);
    ints((unit + "cube").c_str(), GL_TEXTURE_BINDING_CUBE_MAP);
    ints((unit + "sampler").c_str(), GL_SAMPLER_BINDING);
  }
  glActiveTexture(static_cast<GLenum>(active));
  ints("viewport", GL_VIEWPORT, 4);
  ints("scissor_box", GL_SCISSOR_BOX, 4);
  const std::pair<const char*, GLenum> enables[] = {
      {"depth_test", GL_DEPTH_TEST},
      {"blend", GL_BLEND},
      {"cull_face", GL_CULL_FACE},
      {"scissor_test", GL_SCISSOR_TEST},
      {"stencil_test", GL_STENCIL_TEST},
      {"polygon_offset_fill", GL_POLYGON_OFFSET_FILL},
      {"sample_alpha_to_coverage", GL_SAMPLE_ALPHA_TO_COVERAGE},
      {"sample_coverage", GL_SAMPLE_COVERAGE},
      {"dither", GL_DITHER},
      {"rasterizer_discard", GL_RASTERIZER_DISCARD},
      {"primitive_restart_fixed_index", GL_PRIMITIVE_RESTART_FIXED_INDEX}};
  for (const auto& [name, e] : enables) s[name] = {double(glIsEnabled(e))};
  ints("blend_src_rgb", GL_BLEND_SRC_RGB);
  ints("blend_dst_rgb", GL_BLEND_DST_RGB);
  ints("blend_src_alpha", GL_BLEND_SRC_ALPHA);
  ints("blend_dst_alpha", GL_BLEND_DST_ALPHA);
  ints("blend_equation_rgb", GL_BLEND_EQUATION_RGB);
  ints("blend_equation_alpha", GL_BLEND_EQUATION_ALPHA);
  floats("blend_color", GL_BLEND_COLOR, 4);
  floats("clear_color", GL_COLOR_CLEAR_VALUE, 4);
  bools("color_mask", GL_COLOR_WRITEMASK, 4);
  bools("depth_mask", GL_DEPTH_WRITEMASK);
  ints("stencil_writemask", GL_STENCIL_WRITEMASK);
  ints("stencil_back_writemask", GL_STENCIL_BACK_WRITEMASK);
  ints("depth_func", GL_DEPTH_FUNC);
  floats("depth_range", GL_DEPTH_RANGE, 2);
  ints("cull_face_mode", GL_CULL_FACE_MODE);
  ints("front_face", GL_FRONT_FACE);
  floats("polygon_offset_factor", GL_POLYGON_OFFSET_FACTOR);
  floats("polygon_offset_units", GL_POLYGON_OFFSET_UNITS);
  floats("clear_depth", GL_DEPTH_CLEAR_VALUE);
  ints("clear_stencil", GL_STENCIL_CLEAR_VALUE);
  ints("stencil_func", GL_STENCIL_FUNC);
  ints("stencil_ref", GL_STENCIL_REF);
  ints("stencil_value_mask", GL_STENCIL_VALUE_MASK);
  ints("stencil_fail", GL_STENCIL_FAIL);
  ints("stencil_pass_depth_fail", GL_STENCIL_PASS_DEPTH_FAIL);
  ints("stencil_pass_depth_pass", GL_STENCIL_PASS_DEPTH_PASS);
  ints("stencil_back_func", GL_STENCIL_BACK_FUNC);
  ints("stencil_back_ref", GL_STENCIL_BACK_REF);
  ints("stencil_back_value_mask", GL_STENCIL_BACK_VALUE_MASK);
  ints("stencil_back_fail", GL_STENCIL_BACK_FAIL);
  ints("stencil_back_pass_depth_fail", GL_STENCIL_BACK_PASS_DEPTH_FAIL);
  ints("stencil_back_pass_depth_pass", GL_STENCIL_BACK_PASS_DEPTH_PASS);
  floats("line_width", GL_LINE_WIDTH);
  ints("pack_alignment", GL_PACK_ALIGNMENT);
  ints("unpack_alignment", GL_UNPACK_ALIGNMENT);
  ints("pack_row_length", GL_PACK_ROW_LENGTH);
  ints("unpack_row_length", GL_UNPACK_ROW_LENGTH);
  return s;
}

GLuint compileHostProgram() {
  const char* vs = "#version 300 es\nvoid main() { gl_Position = vec4(0.0); }\n";
  const char* fs =
      "#version 300 es\nprecision mediump float;\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n";
  GLuint program = glCreateProgram();
  for (auto [type, source] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
    GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    glAttachShader(program, shader);
    glDeleteShader(shader);
  }
  glLinkProgram(program);
  return program;
}

class ApiGlState : public skin::test::GlTest {};

TEST_F(ApiGlState, EveryItemOfTheContractIsAsTheHostLeftIt) {
  const skin::api::Scene head = skin::api::Scene::builtinHead();
  skin::api::RendererOptions options;
  options.preset = "low";
  options.get_proc_address = hostProcAddress;
  skin::api::Renderer renderer(head, options);

  // The host's objects: a framebuffer (drawn into), a second one for reads, a VAO with an
  // element buffer, buffers on every binding point, textures on every unit, samplers.
  GLuint fbo[2], color[2], rbo, vao, buffers[5], program = compileHostProgram();
  glGenFramebuffers(2, fbo);
  glGenTextures(2, color);
  for (int i = 0; i < 2; ++i) {
    glBindTexture(GL_TEXTURE_2D, color[i]);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, 80, 60);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[i]);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color[i], 0);
  }
  glGenRenderbuffers(1, &rbo);
  glBindRenderbuffer(GL_RENDERBUFFER, rbo);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT16, 8, 8);
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(5, buffers);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[0]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, 16, nullptr, GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, buffers[2]);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffers[3]);
  glBindBuffer(GL_UNIFORM_BUFFER, buffers[4]);
  glUseProgram(program);
  GLint max_units = 0;
  glGetIntegerv(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS, &max_units);
  const int units = std::min(max_units, 192);
  std::vector<GLuint> textures(static_cast<std::size_t>(units) * 4), samplers(units);
  glGenTextures(static_cast<GLsizei>(textures.size()), textures.data());
  glGenSamplers(units, samplers.data());
  const GLenum targets[4] = {GL_TEXTURE_2D, GL_TEXTURE_3D, GL_TEXTURE_2D_ARRAY,
                             GL_TEXTURE_CUBE_MAP};
  for (int u = 0; u < units; ++u) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + u));
    for (int t = 0; t < 4; ++t)
      glBindTexture(targets[t], textures[static_cast<std::size_t>(u) * 4 + t]);
    glBindSampler(static_cast<GLuint>(u), samplers[static_cast<std::size_t>(u)]);
  }
  glActiveTexture(GL_TEXTURE5);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo[0]);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo[1]);
  glViewport(3, 4, 50, 40);
  glScissor(1, 2, 30, 20);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glEnable(GL_CULL_FACE);
  glEnable(GL_SCISSOR_TEST);
  glEnable(GL_STENCIL_TEST);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
  glEnable(GL_SAMPLE_COVERAGE);
  glDisable(GL_DITHER);
  glEnable(GL_PRIMITIVE_RESTART_FIXED_INDEX);
  glBlendFuncSeparate(GL_SRC_COLOR, GL_DST_ALPHA, GL_CONSTANT_COLOR, GL_ONE_MINUS_SRC_ALPHA);
  glBlendEquationSeparate(GL_FUNC_SUBTRACT, GL_MAX);
  glBlendColor(0.1f, 0.2f, 0.3f, 0.4f);
  glClearColor(0.5f, 0.25f, 0.125f, 0.75f);
  glColorMask(GL_FALSE, GL_TRUE, GL_FALSE, GL_TRUE);
  glDepthMask(GL_FALSE);
  glStencilMaskSeparate(GL_FRONT, 0x0f);
  glStencilMaskSeparate(GL_BACK, 0xf0);
  glDepthFunc(GL_GEQUAL);
  glDepthRangef(0.25f, 0.75f);
  glCullFace(GL_FRONT);
  glFrontFace(GL_CW);
  glPolygonOffset(2.0f, 3.0f);
  glClearDepthf(0.5f);
  glClearStencil(7);
  glStencilFuncSeparate(GL_FRONT, GL_LEQUAL, 3, 0x7f);
  glStencilFuncSeparate(GL_BACK, GL_NOTEQUAL, 5, 0x3f);
  glStencilOpSeparate(GL_FRONT, GL_INCR, GL_DECR, GL_INVERT);
  glStencilOpSeparate(GL_BACK, GL_REPLACE, GL_INCR_WRAP, GL_DECR_WRAP);
  glPixelStorei(GL_PACK_ALIGNMENT, 2);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 8);
  glPixelStorei(GL_PACK_ROW_LENGTH, 17);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 19);
  ASSERT_EQ(glGetError(), GLenum(GL_NO_ERROR)) << "the test's own setup";

  const StateDump before = readState(units);
  renderer.render({fbo[0], 10, 5, 64, 48});
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  const StateDump after = readState(units);
  // A second frame (no re-allocation this time) keeps it too.
  renderer.render({fbo[0], 10, 5, 64, 48});
  const StateDump after_second = readState(units);
  for (const auto& [name, values] : before) {
    EXPECT_EQ(after.at(name), values) << name << " changed across a frame";
    EXPECT_EQ(after_second.at(name), values) << name << " changed across the second frame";
  }
  // Rasterizer discard is in the contract too, but a host cannot render with it on; it is
  // checked on its own: on before the frame, still on after.
  glEnable(GL_RASTERIZER_DISCARD);
  renderer.render({fbo[0], 10, 5, 64, 48});
  EXPECT_TRUE(glIsEnabled(GL_RASTERIZER_DISCARD));
  glDisable(GL_RASTERIZER_DISCARD);

  // Put GL's defaults back for the other tests of this binary (one context per binary).
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
  glDisable(GL_SAMPLE_COVERAGE);
  glEnable(GL_DITHER);
  glDisable(GL_PRIMITIVE_RESTART_FIXED_INDEX);
  glBlendFuncSeparate(GL_ONE, GL_ZERO, GL_ONE, GL_ZERO);
  glBlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(~0u);
  glDepthFunc(GL_LESS);
  glDepthRangef(0.0f, 1.0f);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glPolygonOffset(0.0f, 0.0f);
  glStencilFunc(GL_ALWAYS, 0, ~0u);
  glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindVertexArray(0);
  glUseProgram(0);
  for (int u = 0; u < units; ++u) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + u));
    for (GLenum target : targets) glBindTexture(target, 0);
    glBindSampler(static_cast<GLuint>(u), 0);
  }
  glActiveTexture(GL_TEXTURE0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
  glDeleteSamplers(units, samplers.data());
  glDeleteBuffers(5, buffers);
  glDeleteVertexArrays(1, &vao);
  glDeleteRenderbuffers(1, &rbo);
  glDeleteFramebuffers(2, fbo);
  glDeleteTextures(2, color);
  glDeleteProgram(program);
}

}  // namespace
