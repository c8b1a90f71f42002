// The array sizes C++ and GLSL share, kMaxLights (passes/pass_inputs.hpp) and
// PoissonBlurPass::kMaxTaps, reach the shaders only as the defines MAX_LIGHTS and MAX_TAPS: no
// shader declares its own value, a program built without the define does not compile, and the
// linked program's arrays have exactly the C++ size.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "gl/gl.hpp"
#include "gl/program.hpp"
#include "gl/shader_source.hpp"
#include "gl_test_env.hpp"
#include "passes/final_pass.hpp"
#include "passes/pass_inputs.hpp"
#include "passes/poisson_blur_pass.hpp"

namespace skin {
namespace {

// The uniform arrays each limit sizes, as "uniform <type> <name>[<size>]".
struct LimitedArray {
  const char* uniform;
  const char* define;
};
constexpr LimitedArray kLimitedArrays[] = {
    {"u_light_direction", "MAX_LIGHTS"},
    {"u_light_radiance", "MAX_LIGHTS"},
    {"u_taps", "MAX_TAPS"},
    {"u_tap_weights", "MAX_TAPS"},
};

TEST(ShaderLimits, NoEmbeddedShaderDefinesALimitOfItsOwn) {
  const std::regex own_define(R"(#\s*define\s+MAX_(LIGHTS|TAPS)\b)");
  for (const EmbeddedShader& shader : embeddedShaders()) {
    EXPECT_FALSE(std::regex_search(shader.source, own_define)) << shader.path;
  }
}

TEST(ShaderLimits, LimitedArraysAreSizedByTheDefineOnly) {
  for (const LimitedArray& array : kLimitedArrays) {
    const std::regex declaration(std::string(R"(uniform\s+\w+\s+)") + array.uniform +
                                 R"(\s*\[\s*(\w+)\s*\])");
    int declarations = 0;
    for (const EmbeddedShader& shader : embeddedShaders()) {
      const std::string source = shader.source;
      for (auto it = std::sregex_iterator(source.begin(), source.end(), declaration);
           it != std::sregex_iterator(); ++it) {
        ++declarations;
        EXPECT_EQ((*it)[1].str(), array.define) << shader.path << ": " << array.uniform;
      }
    }
    // lighting.glsl is inlined into irradiance.frag and final.frag; the taps live in
    // poisson_blur.frag. None found would mean this test no longer looks at anything.
    EXPECT_GT(declarations, 0) << array.uniform;
  }
}

class ShaderLimitsGlTest : public test::GlTest {};

std::string compileError(const std::string& vertex, const std::string& fragment,
                         const std::vector<std::string>& defines) {
  try {
    Program program(vertex, fragment, defines);
  } catch (const GlError& e) {
    return e.what();
  }
  return "";
}

TEST_F(ShaderLimitsGlTest, ProgramsWithoutTheLimitDefinesDoNotCompile) {
  const std::string irradiance = compileError("texture_space.vert", "irradiance.frag", {});
  EXPECT_NE(irradiance.find("MAX_LIGHTS"), std::string::npos) << irradiance;
  const std::string final_pass = compileError("final.vert", "final.frag", {});
  EXPECT_NE(final_pass.find("MAX_LIGHTS"), std::string::npos) << final_pass;
  const std::string blur = compileError("fullscreen.vert", "poisson_blur.frag", {});
  EXPECT_NE(blur.find("MAX_TAPS"), std::string::npos) << blur;
  // With them, they do.
  EXPECT_EQ(compileError("texture_space.vert", "irradiance.frag", {maxLightsDefine()}), "");
  // The final pass also sizes its stage samplers and folded-shadow taps from C++.
  const std::string final_lights_only =
      compileError("final.vert", "final.frag", {maxLightsDefine()});
  EXPECT_NE(final_lights_only.find("MAX_TEXTURE_STAGES"), std::string::npos) << final_lights_only;
  EXPECT_NE(final_lights_only.find("FOLDED_SHADOW_TAPS"), std::string::npos) << final_lights_only;
  EXPECT_EQ(compileError("final.vert", "final.frag", FinalPass::programDefines()), "");
  EXPECT_EQ(
      compileError("fullscreen.vert", "poisson_blur.frag", {PoissonBlurPass::maxTapsDefine()}), "");
}

// The declared size of an active uniform array of `program`, 0 when it is not active.
GLint activeArraySize(const Program& program, const std::string& uniform) {
  GLint count = 0;
  glGetProgramiv(program.name(), GL_ACTIVE_UNIFORMS, &count);
  for (GLint i = 0; i < count; ++i) {
    char name[128] = {};
    GLint size = 0;
    GLenum type = 0;
    glGetActiveUniform(program.name(), static_cast<GLuint>(i), sizeof name, nullptr, &size, &type,
                       name);
    if (uniform + "[0]" == name || uniform == name) return size;
  }
  return 0;
}

TEST_F(ShaderLimitsGlTest, LinkedArraysHaveTheCppSizes) {
  const Program irradiance("texture_space.vert", "irradiance.frag",
                           lightMapStoreDefines(true, {maxLightsDefine()}));
  EXPECT_EQ(activeArraySize(irradiance, "u_light_direction"), kMaxLights);
  EXPECT_EQ(activeArraySize(irradiance, "u_light_radiance"), kMaxLights);
  const Program final_pass("final.vert", "final.frag", FinalPass::programDefines());
  EXPECT_EQ(activeArraySize(final_pass, "u_light_direction"), kMaxLights);
  const Program blur("fullscreen.vert", "poisson_blur.frag",
                     lightMapStoreDefines(false, {PoissonBlurPass::maxTapsDefine()}));
  EXPECT_EQ(activeArraySize(blur, "u_taps"), PoissonBlurPass::kMaxTaps);
  EXPECT_EQ(activeArraySize(blur, "u_tap_weights"), PoissonBlurPass::kMaxTaps);
}

}  // namespace
}  // namespace skin
