// Shader errors name the file and the line as written.
#include <gtest/gtest.h>

#include "gl/gl.hpp"
#include "gl/program.hpp"
#include "gl/shader_source.hpp"

namespace skin {
namespace {

TEST(ShaderLog, MesaFormatBecomesFileAndLine) {
  EXPECT_EQ(annotateShaderLog("0:12(5): error: `foo' undeclared\n", "shaders_es/final.frag", 0),
            "shaders_es/final.frag:12: error: `foo' undeclared");
}

TEST(ShaderLog, VendorFormatAndOffset) {
  EXPECT_EQ(annotateShaderLog("ERROR: 0:7: 'x' : syntax error", "shaders_es/a.vert", 0),
            "shaders_es/a.vert:7: 'x' : syntax error");
}

TEST(ShaderLog, LinesWithoutLocationKeepTheFileName) {
  EXPECT_EQ(annotateShaderLog("link error\n", "shaders_es/a.vert", 0),
            "shaders_es/a.vert: link error");
}

TEST(EmbeddedShaders, EveryPassShaderIsEmbeddedAndStartsWithVersion300es) {
  for (const char* name : {"texture_space.vert", "irradiance.frag", "stretch_map.frag",
                           "fullscreen.vert", "poisson_blur.frag", "shadow.vert", "shadow.frag",
                           "final.vert", "final.frag", "texture_view.frag"}) {
    const EmbeddedShader& shader = findShader(name);
    EXPECT_EQ(std::string(shader.source).rfind("#version 300 es\n", 0), 0u) << name;
    // GLSL ES 3.00 needs a default float precision in fragment shaders: say it explicitly.
    EXPECT_NE(std::string(shader.source).find("precision "), std::string::npos) << name;
  }
}

TEST(EmbeddedShaders, UnknownShaderIsNamed) {
  try {
    findShader("nope.frag");
    FAIL();
  } catch (const GlError& e) {
    EXPECT_NE(std::string(e.what()).find("shaders_es/nope.frag"), std::string::npos);
  }
}

}  // namespace
}  // namespace skin
