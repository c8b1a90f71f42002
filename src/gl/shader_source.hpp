// Shader sources embedded into the binary from shaders_es/ by cmake/embed_shaders.py.
#pragma once

#include <string>
#include <vector>

namespace skin {

struct EmbeddedShader {
  const char* path;    // "shaders_es/<name>", for error messages
  const char* source;  // GLSL ES 3.00 text
};

const std::vector<EmbeddedShader>& embeddedShaders();

// The embedded source of shaders_es/<name>; throws std::runtime_error naming it when absent.
const EmbeddedShader& findShader(const std::string& name);

}  // namespace skin
