// A linked GLSL ES 3.00 program built from two files of shaders_es/.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

#include "gl/objects.hpp"

namespace skin {

struct ProgramBinaryKey;  // gl/program_binary_cache.hpp

class Program {
 public:
  // Compiles shaders_es/<vertex> and shaders_es/<fragment>; `defines` become `#define` lines
  // after the #version line. Throws GlError with "shaders_es/<file>:<line>: <message>".
  // With a ProgramBinaryCache configured it first tries the cached binary for these sources and
  // this driver, and stores the binary after a compile (see program_binary_cache.hpp).
  Program(const std::string& vertex, const std::string& fragment,
          const std::vector<std::string>& defines = {});

  // The cache key the constructor uses for these files and defines on the current context.
  static ProgramBinaryKey binaryKey(const std::string& vertex, const std::string& fragment,
                                    const std::vector<std::string>& defines = {});
  // True when the constructor linked this program from the binary cache, not from source.
  bool loadedFromBinaryCache() const { return loaded_from_binary_cache_; }

  void use() const { glUseProgram(program_.get()); }
  GLuint name() const { return program_.get(); }
  // -1 when the uniform is absent or optimised out (setting it is then a no-op, as in GL).
  GLint uniform(const char* name) const;

  void set(const char* name, int value) const { glUniform1i(uniform(name), value); }
  void set(const char* name, float value) const { glUniform1f(uniform(name), value); }
  void set(const char* name, const glm::vec2& v) const { glUniform2f(uniform(name), v.x, v.y); }
  void set(const char* name, const glm::vec3& v) const {
    glUniform3f(uniform(name), v.x, v.y, v.z);
  }
  void set(const char* name, const glm::vec4& v) const {
    glUniform4f(uniform(name), v.x, v.y, v.z, v.w);
  }
  void set(const char* name, const glm::mat3& m) const;
  void set(const char* name, const glm::mat4& m) const;
  void setArray(const char* name, const std::vector<glm::vec2>& values) const;
  void setArray(const char* name, const std::vector<glm::vec3>& values) const;

 private:
  ProgramName program_;
  std::string label_;
  bool loaded_from_binary_cache_ = false;
  mutable std::unordered_map<std::string, GLint> uniforms_;
};

// Rewrites Mesa/ANGLE/vendor info logs ("0:12(5): error: ...", "ERROR: 0:12: ...") so each
// message starts with "<path>:<line>:", the line counted in the file as written.
std::string annotateShaderLog(const std::string& log, const std::string& path, int line_offset);

}  // namespace skin
