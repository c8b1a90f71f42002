// A mesh uploaded once: one interleaved vertex buffer, one 32-bit index buffer, one VAO.
// Attribute locations are fixed so every shader in shaders_es/ agrees on them.
#pragma once

#include "gl/objects.hpp"
#include "scene/scene.hpp"

namespace skin {

namespace attribute {
inline constexpr GLuint kPosition = 0;
inline constexpr GLuint kNormal = 1;
inline constexpr GLuint kTangent = 2;
inline constexpr GLuint kUv0 = 3;
inline constexpr GLuint kLightMapUv = 4;
}  // namespace attribute

class MeshBuffer {
 public:
  MeshBuffer() = default;
  explicit MeshBuffer(const Mesh& mesh);
  void draw() const;
  std::size_t bytes() const { return bytes_; }

 private:
  VertexArrayName vertex_array_;
  BufferName vertices_;
  BufferName indices_;
  GLsizei index_count_ = 0;
  std::size_t bytes_ = 0;
};

}  // namespace skin
