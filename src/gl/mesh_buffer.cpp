#include "gl/mesh_buffer.hpp"

#include <cstddef>
#include <vector>

namespace skin {

MeshBuffer::MeshBuffer(const std::vector<MeshVertex>& vertices,
                       const std::vector<std::uint32_t>& indices, const std::string& name)
    : vertex_array_(genVertexArray()), vertices_(genBuffer()), indices_(genBuffer()) {
  using Vertex = MeshVertex;
  glBindVertexArray(vertex_array_.get());
  glBindBuffer(GL_ARRAY_BUFFER, vertices_.get());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
               vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_.get());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  checkGl("glBufferData(mesh '" + name + "')");
  auto attrib = [](GLuint location, GLint components, std::size_t offset) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offset));
  };
  attrib(attribute::kPosition, 3, offsetof(Vertex, position));
  attrib(attribute::kNormal, 3, offsetof(Vertex, normal));
  attrib(attribute::kTangent, 4, offsetof(Vertex, tangent));
  attrib(attribute::kUv0, 2, offsetof(Vertex, uv0));
  attrib(attribute::kLightMapUv, 2, offsetof(Vertex, light_map_uv));
  glBindVertexArray(0);
  index_count_ = static_cast<GLsizei>(indices.size());
  bytes_ = vertices.size() * sizeof(Vertex) + indices.size() * sizeof(std::uint32_t);
}

void MeshBuffer::draw() const {
  glBindVertexArray(vertex_array_.get());
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void MeshBuffer::draw(const TriangleSubset* subset) const {
  if (!subset) {
    draw();
    return;
  }
  if (subset->indexCount() == 0) return;
  glBindVertexArray(vertex_array_.get());
  // The element binding is vertex-array state: borrow it for this draw, then put it back.
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, subset->buffer());
  glDrawElements(GL_TRIANGLES, subset->indexCount(), GL_UNSIGNED_INT, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_.get());
  glBindVertexArray(0);
}

void TriangleSubset::upload(const std::vector<std::uint32_t>& indices) {
  if (!buffer_) buffer_ = genBuffer();
  // Filled through the copy-write target: the element binding is vertex-array state, which
  // a core profile has none of outside a vertex array.
  glBindBuffer(GL_COPY_WRITE_BUFFER, buffer_.get());
  // Orphan and refill: the driver need not wait for last frame's draws to finish reading.
  glBufferData(GL_COPY_WRITE_BUFFER,
               static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
               GL_STREAM_DRAW);
  glBindBuffer(GL_COPY_WRITE_BUFFER, 0);
  checkGl("glBufferData(facing triangles, " + std::to_string(indices.size() / 3) + ")");
  index_count_ = static_cast<GLsizei>(indices.size());
}

}  // namespace skin
