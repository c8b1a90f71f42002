#include "gl/program.hpp"

#include <glm/gtc/type_ptr.hpp>
#include <optional>
#include <regex>
#include <sstream>

#include "gl/program_binary_cache.hpp"
#include "gl/shader_source.hpp"

namespace skin {

const EmbeddedShader& findShader(const std::string& name) {
  const std::string path = "shaders_es/" + name;
  for (const auto& shader : embeddedShaders()) {
    if (path == shader.path) return shader;
  }
  throw GlError(path + ": no such shader was embedded at build time");
}

std::string annotateShaderLog(const std::string& log, const std::string& path, int line_offset) {
  // Matches "0:12(5): error", "0:12: error", "ERROR: 0:12: msg".
  static const std::regex kLocation(R"((?:ERROR:\s*|WARNING:\s*)?\d+:(\d+)(?:\(\d+\))?:\s*)");
  std::istringstream in(log);
  std::ostringstream out;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::smatch match;
    if (!first) out << "\n";
    first = false;
    if (std::regex_search(line, match, kLocation) && match.position(0) == 0) {
      const int source_line = std::stoi(match[1].str()) - line_offset;
      out << path << ":" << source_line << ": " << match.suffix().str();
    } else {
      out << path << ": " << line;
    }
  }
  return out.str();
}

namespace {

// Inserts the defines after the #version line and keeps line numbers as in the file with a
// #line directive, so error messages point at the file as written.
std::string withDefines(const std::string& source, const std::vector<std::string>& defines,
                        int* line_offset) {
  *line_offset = 0;
  if (defines.empty()) return source;
  const std::size_t end_of_version = source.find('\n');
  if (end_of_version == std::string::npos) return source;
  std::string result = source.substr(0, end_of_version + 1);
  for (const auto& define : defines) result += "#define " + define + "\n";
  result += "#line 2\n";
  result += source.substr(end_of_version + 1);
  return result;
}

// The text glShaderSource gets, and the offset of its line numbers from the file's.
struct FinalSource {
  std::string text;
  int line_offset = 0;
};

FinalSource finalSource(const EmbeddedShader& shader, const std::vector<std::string>& defines) {
  FinalSource source;
  source.text = withDefines(shader.source, defines, &source.line_offset);
  return source;
}

ShaderName compile(GLenum type, const EmbeddedShader& shader, const FinalSource& source) {
  ShaderName name(glCreateShader(type));
  if (!name)
    throw GlError(std::string(shader.path) +
                  ": glCreateShader failed: " + glErrorName(glGetError()));
  const char* sources[] = {source.text.c_str()};
  glShaderSource(name.get(), 1, sources, nullptr);
  glCompileShader(name.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(name.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(name.get(), GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(name.get(), length, nullptr, log.data());
    throw GlError("shader compile failed: " +
                  annotateShaderLog(log.c_str(), shader.path, source.line_offset));
  }
  return name;
}

ProgramBinaryKey keyOf(const std::string& label, const FinalSource& vertex,
                       const FinalSource& fragment) {
  return programBinaryKey(label, currentDriverIdentity(), {vertex.text, fragment.text});
}

}  // namespace

Program::Program(const std::string& vertex, const std::string& fragment,
                 const std::vector<std::string>& defines)
    : label_(vertex + "+" + fragment) {
  const EmbeddedShader& vs_source = findShader(vertex);
  const EmbeddedShader& fs_source = findShader(fragment);
  const FinalSource vs_text = finalSource(vs_source, defines);
  const FinalSource fs_text = finalSource(fs_source, defines);

  std::optional<ProgramBinaryKey> cache_key;
  if (ProgramBinaryCache::enabled()) {
    const std::vector<GLenum> formats = ProgramBinaryCache::supportedFormats();
    if (formats.empty()) {
      ProgramBinaryCache::noteUnsupported();
    } else {
      cache_key = keyOf(label_, vs_text, fs_text);
      ProgramName cached(glCreateProgram());
      if (cached && ProgramBinaryCache::load(cached.get(), *cache_key, formats)) {
        program_ = std::move(cached);
        loaded_from_binary_cache_ = true;
        return;
      }
      // A refused binary leaves `cached` unlinked; a fresh object keeps the source path below
      // exactly as it is without a cache.
    }
  }

  ShaderName vs = compile(GL_VERTEX_SHADER, vs_source, vs_text);
  ShaderName fs = compile(GL_FRAGMENT_SHADER, fs_source, fs_text);
  program_ = ProgramName(glCreateProgram());
  if (!program_) throw GlError(label_ + ": glCreateProgram failed: " + glErrorName(glGetError()));
  glAttachShader(program_.get(), vs.get());
  glAttachShader(program_.get(), fs.get());
  // Without the hint a driver may drop what glGetProgramBinary needs once the program links.
  if (cache_key && glad_glProgramParameteri)
    glProgramParameteri(program_.get(), GL_PROGRAM_BINARY_RETRIEVABLE_HINT, GL_TRUE);
  glLinkProgram(program_.get());
  GLint ok = GL_FALSE;
  glGetProgramiv(program_.get(), GL_LINK_STATUS, &ok);
  glDetachShader(program_.get(), vs.get());
  glDetachShader(program_.get(), fs.get());
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program_.get(), GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program_.get(), length, nullptr, log.data());
    throw GlError("shaders_es/" + label_ + ": link failed: " + std::string(log.c_str()));
  }
  if (cache_key) ProgramBinaryCache::store(program_.get(), *cache_key);
}

ProgramBinaryKey Program::binaryKey(const std::string& vertex, const std::string& fragment,
                                    const std::vector<std::string>& defines) {
  return keyOf(vertex + "+" + fragment, finalSource(findShader(vertex), defines),
               finalSource(findShader(fragment), defines));
}

GLint Program::uniform(const char* name) const {
  auto it = uniforms_.find(name);
  if (it != uniforms_.end()) return it->second;
  const GLint location = glGetUniformLocation(program_.get(), name);
  uniforms_.emplace(name, location);
  return location;
}

void Program::set(const char* name, const glm::mat3& m) const {
  glUniformMatrix3fv(uniform(name), 1, GL_FALSE, glm::value_ptr(m));
}
void Program::set(const char* name, const glm::mat4& m) const {
  glUniformMatrix4fv(uniform(name), 1, GL_FALSE, glm::value_ptr(m));
}
void Program::setArray(const char* name, const std::vector<glm::vec2>& values) const {
  if (values.empty()) return;
  glUniform2fv(uniform(name), static_cast<GLsizei>(values.size()), glm::value_ptr(values[0]));
}
void Program::setArray(const char* name, const std::vector<glm::vec3>& values) const {
  if (values.empty()) return;
  glUniform3fv(uniform(name), static_cast<GLsizei>(values.size()), glm::value_ptr(values[0]));
}

}  // namespace skin
