#include "gl/texture.hpp"

#include <glm/gtc/packing.hpp>

namespace skin {

Texture2D::Texture2D(int width, int height, const TextureFormat& format, const void* pixels,
                     const SamplerState& sampler, const std::string& label, bool mipmaps)
    : name_(genTexture()), width_(width), height_(height), format_(&format), mipmaps_(mipmaps) {
  glBindTexture(GL_TEXTURE_2D, name_.get());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(format.internal_format), width, height, 0,
               format.format, format.type, pixels);
  checkGl("glTexImage2D(" + label + ", " + std::to_string(width) + "x" + std::to_string(height) +
          " " + format.name + ")");
  if (mipmaps) glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, static_cast<GLint>(sampler.min_filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, static_cast<GLint>(sampler.mag_filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, static_cast<GLint>(sampler.wrap));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, static_cast<GLint>(sampler.wrap));
  checkGl("glTexParameteri(" + label + ")");
}

void Texture2D::bind(int unit) const {
  glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
  glBindTexture(GL_TEXTURE_2D, name_.get());
}

std::size_t Texture2D::bytes() const {
  const std::size_t base = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) *
                           format_->bytes_per_texel;
  return mipmaps_ ? base * 4 / 3 : base;
}

namespace {

void requireComplete(const std::string& label) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError("glCheckFramebufferStatus(" + label + "): " + framebufferStatusName(status));
  }
}

// A viewport larger than the allocation would draw outside it silently (GL clips to the
// attachment); that is always a caller's sizing error.
void requireViewportFits(int viewport_width, int viewport_height, int width, int height,
                         const std::string& label) {
  if (viewport_width <= 0 || viewport_height <= 0 || viewport_width > width ||
      viewport_height > height) {
    throw GlError(label + ": viewport " + std::to_string(viewport_width) + "x" +
                  std::to_string(viewport_height) + " does not fit its " + std::to_string(width) +
                  "x" + std::to_string(height) + " allocation");
  }
}

}  // namespace

RenderTarget::RenderTarget(int width, int height, const TextureFormat& format,
                           DepthAttachment depth, const std::string& label,
                           const SamplerState& sampler)
    : color_(width, height, format, nullptr, sampler, label),
      framebuffer_(genFramebuffer()),
      label_(label) {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_.name(), 0);
  if (depth == DepthAttachment::kRenderbuffer24) {
    depth_ = genRenderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, depth_.get());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    checkGl("glRenderbufferStorage(" + label + " depth)");
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.get());
  }
  requireComplete(label + ", " + format.name);
}

void RenderTarget::uploadRgba8(const std::vector<std::uint8_t>& rgba) const {
  if (rgba.size() != static_cast<std::size_t>(width()) * height() * 4 ||
      color_.format().type != GL_UNSIGNED_BYTE) {
    throw GlError(label_ + ": 8-bit upload does not fit this target");
  }
  glBindTexture(GL_TEXTURE_2D, color_.name());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width(), height(), GL_RGBA, GL_UNSIGNED_BYTE,
                  rgba.data());
  checkGl("glTexSubImage2D(" + label_ + ")");
}

MrtFramebuffer::MrtFramebuffer(const Texture2D& first, const Texture2D& second, GLuint shared_depth,
                               const std::string& label)
    : framebuffer_(genFramebuffer()), width_(first.width()), height_(first.height()) {
  if (second.width() != width_ || second.height() != height_) {
    throw GlError(label + ": the two colour attachments differ in size");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, first.name(), 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, second.name(), 0);
  if (shared_depth != 0) {
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, shared_depth);
  }
  // Draw-buffer state belongs to the framebuffer: set once here.
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  checkGl("glDrawBuffers(" + label + ")");
  requireComplete(label + ", " + first.format().name + " + " + second.format().name);
}

void MrtFramebuffer::bindForDrawing() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glViewport(0, 0, width_, height_);
}

void MrtFramebuffer::bindForDrawing(int viewport_width, int viewport_height) const {
  requireViewportFits(viewport_width, viewport_height, width_, height_, "MRT framebuffer");
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glViewport(0, 0, viewport_width, viewport_height);
}

DepthBuffer::DepthBuffer(int width, int height, const std::string& label)
    : renderbuffer_(genRenderbuffer()), width_(width), height_(height) {
  glBindRenderbuffer(GL_RENDERBUFFER, renderbuffer_.get());
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  checkGl("glRenderbufferStorage(" + label + ")");
}

void RenderTarget::attachSharedDepth(GLuint depth_renderbuffer) const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                            depth_renderbuffer);
  requireComplete(label_ + " with the shared cull-mask depth");
}

void RenderTarget::bindForDrawing() const {
  glBindFramebuffer(GL_FRAMEBUFFER, draw_through_ ? draw_through_ : framebuffer_.get());
  glViewport(0, 0, width(), height());
}

void RenderTarget::bindForDrawing(int viewport_width, int viewport_height) const {
  requireViewportFits(viewport_width, viewport_height, width(), height(), label_);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_through_ ? draw_through_ : framebuffer_.get());
  glViewport(0, 0, viewport_width, viewport_height);
}

std::size_t RenderTarget::bytes() const {
  std::size_t total = color_.bytes();
  if (depth_) total += static_cast<std::size_t>(width()) * height() * 4;
  return total;
}

std::vector<std::uint8_t> RenderTarget::readRgba8() const {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width()) * height() * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (color_.format().type == GL_UNSIGNED_BYTE) {
    glReadPixels(0, 0, width(), height(), GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    checkGl("glReadPixels(" + label_ + ")");
    return pixels;
  }
  const std::vector<float> values = readRgbaFloat();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const float v = values[i] < 0.0f ? 0.0f : (values[i] > 1.0f ? 1.0f : values[i]);
    pixels[i] = static_cast<std::uint8_t>(v * 255.0f + 0.5f);
  }
  return pixels;
}

std::vector<float> RenderTarget::readRgbaFloat() const {
  const std::size_t count = static_cast<std::size_t>(width()) * height() * 4;
  std::vector<float> values(count);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (color_.format().type == GL_UNSIGNED_BYTE) {
    std::vector<std::uint8_t> bytes(count);
    glReadPixels(0, 0, width(), height(), GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    checkGl("glReadPixels(" + label_ + ")");
    for (std::size_t i = 0; i < count; ++i) values[i] = bytes[i] / 255.0f;
    return values;
  }
  // Float targets: RGBA/FLOAT is the pair GLES guarantees with EXT_color_buffer_float; with
  // only the half-float extension a driver may insist on its own read type.
  glReadPixels(0, 0, width(), height(), GL_RGBA, GL_FLOAT, values.data());
  if (glGetError() == GL_NO_ERROR) return values;
  std::vector<std::uint16_t> halves(count);
  glReadPixels(0, 0, width(), height(), GL_RGBA, GL_HALF_FLOAT, halves.data());
  checkGl("glReadPixels(" + label_ + ", GL_HALF_FLOAT)");
  for (std::size_t i = 0; i < count; ++i) values[i] = glm::unpackHalf1x16(halves[i]);
  return values;
}

void RenderTarget::uploadRgbaFloat(const std::vector<float>& rgba) const {
  if (rgba.size() != static_cast<std::size_t>(width()) * height() * 4) {
    throw GlError(label_ + ": upload of " + std::to_string(rgba.size()) + " floats into a " +
                  std::to_string(width()) + "x" + std::to_string(height()) + " RGBA target");
  }
  glBindTexture(GL_TEXTURE_2D, color_.name());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (color_.format().type == GL_UNSIGNED_BYTE) {
    std::vector<std::uint8_t> bytes(rgba.size());
    for (std::size_t i = 0; i < rgba.size(); ++i) {
      const float v = rgba[i] < 0.0f ? 0.0f : (rgba[i] > 1.0f ? 1.0f : rgba[i]);
      bytes[i] = static_cast<std::uint8_t>(v * 255.0f + 0.5f);
    }
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width(), height(), GL_RGBA, GL_UNSIGNED_BYTE,
                    bytes.data());
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width(), height(), GL_RGBA, GL_FLOAT, rgba.data());
  }
  checkGl("glTexSubImage2D(" + label_ + ")");
}

DepthTarget::DepthTarget(int size, bool with_hair_opacity, const std::string& label)
    : depth_(size, size, formats::kDepth24, nullptr, {GL_LINEAR, GL_LINEAR, GL_CLAMP_TO_EDGE},
             label),
      framebuffer_(genFramebuffer()) {
  if (with_hair_opacity) {
    color_ = Texture2D(size, size, formats::kRgba8, nullptr,
                       {GL_LINEAR, GL_LINEAR, GL_CLAMP_TO_EDGE}, label + " hair opacity");
  }
  // Hardware comparison: a sampler2DShadow lookup returns the filtered (PCF) visibility.
  glBindTexture(GL_TEXTURE_2D, depth_.name());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth_.name(), 0);
  if (color_) {
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_.name(), 0);
  } else {
    const GLenum none = GL_NONE;
    glDrawBuffers(1, &none);
    glReadBuffer(GL_NONE);
  }
  requireComplete(label + ", " + formats::kDepth24.name);
}

void DepthTarget::bindForDrawing() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
  glViewport(0, 0, size(), size());
}

}  // namespace skin
