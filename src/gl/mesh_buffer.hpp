// A mesh uploaded once: one interleaved vertex buffer, one 32-bit index buffer, one VAO.
// Attribute locations are fixed so every shader in shaders_es/ agrees on them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "gl/objects.hpp"

namespace skin {

namespace attribute {
inline constexpr GLuint kPosition = 0;
inline constexpr GLuint kNormal = 1;
inline constexpr GLuint kTangent = 2;
inline constexpr GLuint kUv0 = 3;
inline constexpr GLuint kLightMapUv = 4;
}  // namespace attribute

// One interleaved vertex as every shader reads it (attribute locations above).
struct MeshVertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec4 tangent;
  glm::vec2 uv0;
  glm::vec2 light_map_uv;
};

// Some of a mesh's triangles, as an index buffer of their own, refilled as often as the
// subset changes (per frame: the triangles that can face the camera).
class TriangleSubset {
 public:
  void upload(const std::vector<std::uint32_t>& indices);
  GLuint buffer() const { return buffer_.get(); }
  GLsizei indexCount() const { return index_count_; }

 private:
  BufferName buffer_;
  GLsizei index_count_ = 0;
};

class MeshBuffer {
 public:
  MeshBuffer() = default;
  // `name` is for error messages.
  MeshBuffer(const std::vector<MeshVertex>& vertices, const std::vector<std::uint32_t>& indices,
             const std::string& name);
  void draw() const;
  // Only the triangles of `subset` (indices into this mesh's vertices); all when null.
  void draw(const TriangleSubset* subset) const;
  std::size_t bytes() const { return bytes_; }

 private:
  VertexArrayName vertex_array_;
  BufferName vertices_;
  BufferName indices_;
  GLsizei index_count_ = 0;
  std::size_t bytes_ = 0;
};

}  // namespace skin
