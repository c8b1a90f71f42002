// 2D textures and the framebuffers that render into them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gl/objects.hpp"

namespace skin {

struct TextureFormat {
  GLenum internal_format;
  GLenum format;
  GLenum type;
  int bytes_per_texel;
  const char* name;  // for reports: "RGBA16F"
};

namespace formats {
inline constexpr TextureFormat kRgba8{GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, 4, "RGBA8"};
inline constexpr TextureFormat kSrgba8{GL_SRGB8_ALPHA8, GL_RGBA, GL_UNSIGNED_BYTE, 4,
                                       "SRGB8_ALPHA8"};
inline constexpr TextureFormat kRgba16f{GL_RGBA16F, GL_RGBA, GL_HALF_FLOAT, 8, "RGBA16F"};
inline constexpr TextureFormat kRgba32f{GL_RGBA32F, GL_RGBA, GL_FLOAT, 16, "RGBA32F"};
inline constexpr TextureFormat kR8{GL_R8, GL_RED, GL_UNSIGNED_BYTE, 1, "R8"};
inline constexpr TextureFormat kDepth24{GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT,
                                        4, "DEPTH_COMPONENT24"};
}  // namespace formats

struct SamplerState {
  GLenum min_filter = GL_LINEAR;
  GLenum mag_filter = GL_LINEAR;
  GLenum wrap = GL_CLAMP_TO_EDGE;
};

class Texture2D {
 public:
  Texture2D() = default;
  // `pixels` may be null (storage only). Rows bottom-to-top in GL terms; for images read from
  // files that means row 0 of the file lands at t = 0, matching glTF's v = 0.
  Texture2D(int width, int height, const TextureFormat& format, const void* pixels,
            const SamplerState& sampler, const std::string& label, bool mipmaps = false);

  void bind(int unit) const;
  GLuint name() const { return name_.get(); }
  int width() const { return width_; }
  int height() const { return height_; }
  const TextureFormat& format() const { return *format_; }
  std::size_t bytes() const;
  explicit operator bool() const { return static_cast<bool>(name_); }

 private:
  TextureName name_;
  int width_ = 0;
  int height_ = 0;
  const TextureFormat* format_ = &formats::kRgba8;
  bool mipmaps_ = false;
};

enum class DepthAttachment { kNone, kRenderbuffer24 };

// A texture with a framebuffer that renders into it (and optionally a depth buffer).
class RenderTarget {
 public:
  RenderTarget() = default;
  RenderTarget(int width, int height, const TextureFormat& format, DepthAttachment depth,
               const std::string& label, const SamplerState& sampler = {});
  // Attaches `depth` (a renderbuffer of the same size, owned elsewhere) as the depth buffer:
  // the light maps share one, which holds the texture-space cull mask.
  void attachSharedDepth(GLuint depth_renderbuffer) const;
  // Sends draws to `framebuffer` (a multisampled one of the same size, owned elsewhere, that
  // the owner resolves into this target); 0 draws into the texture again. Read-back and blits
  // keep reading the texture.
  void drawThrough(GLuint framebuffer) { draw_through_ = framebuffer; }

  void bindForDrawing() const;  // framebuffer (or the drawThrough one) + viewport
  // Draws into (0,0)..(viewport_width, viewport_height) of the target only: a light map sized
  // by the view uses a corner of a texture allocated once at the preset's largest size. Throws
  // when the viewport is larger than the allocation.
  void bindForDrawing(int viewport_width, int viewport_height) const;
  GLuint framebuffer() const { return framebuffer_.get(); }
  const Texture2D& texture() const { return color_; }
  int width() const { return color_.width(); }
  int height() const { return color_.height(); }
  std::size_t bytes() const;
  explicit operator bool() const { return static_cast<bool>(framebuffer_); }

  // Read back as linear floats, RGBA, row 0 = GL's bottom row. Works for 8-bit (÷255) and
  // float targets.
  std::vector<float> readRgbaFloat() const;
  std::vector<std::uint8_t> readRgba8() const;
  // Replaces the contents with linear RGBA floats, row 0 = GL's bottom row (tests and
  // reused light maps).
  void uploadRgbaFloat(const std::vector<float>& rgba) const;
  void uploadRgba8(const std::vector<std::uint8_t>& rgba) const;  // 8-bit targets

 private:
  Texture2D color_;
  RenderbufferName depth_;
  FramebufferName framebuffer_;
  GLuint draw_through_ = 0;
  std::string label_;
};

// A framebuffer that renders into two existing textures of one size at once (draw buffers 0
// and 1), optionally with a shared depth buffer: a blur pass writes its stage and the running
// sum of stages in one draw. The textures are owned elsewhere and must outlive it.
class MrtFramebuffer {
 public:
  MrtFramebuffer() = default;
  MrtFramebuffer(const Texture2D& first, const Texture2D& second, GLuint shared_depth,
                 const std::string& label);
  void bindForDrawing() const;  // framebuffer + viewport
  // (0,0)..(viewport_width, viewport_height) of the attachments only (see RenderTarget).
  void bindForDrawing(int viewport_width, int viewport_height) const;
  int width() const { return width_; }
  int height() const { return height_; }
  explicit operator bool() const { return static_cast<bool>(framebuffer_); }

 private:
  FramebufferName framebuffer_;
  int width_ = 0;
  int height_ = 0;
};

// A 24-bit depth renderbuffer owned on its own, for attachment to several targets.
class DepthBuffer {
 public:
  DepthBuffer() = default;
  DepthBuffer(int width, int height, const std::string& label);
  GLuint name() const { return renderbuffer_.get(); }
  std::size_t bytes() const { return static_cast<std::size_t>(width_) * height_ * 4; }
  explicit operator bool() const { return static_cast<bool>(renderbuffer_); }

 private:
  RenderbufferName renderbuffer_;
  int width_ = 0;
  int height_ = 0;
};

// A depth texture with a framebuffer, sampled with hardware depth comparison (PCF), and, when
// the scene has hair, an RGBA8 colour attachment for the coloured opacity of translucent
// casters (the hybrid projective method keeps opaque depth and hair opacity side by side).
class DepthTarget {
 public:
  DepthTarget() = default;
  DepthTarget(int size, bool with_hair_opacity, const std::string& label);
  void bindForDrawing() const;
  const Texture2D& texture() const { return depth_; }
  const Texture2D& hairOpacity() const { return color_; }
  bool hasHairOpacity() const { return static_cast<bool>(color_); }
  GLuint framebuffer() const { return framebuffer_.get(); }
  int size() const { return depth_.width(); }
  std::size_t bytes() const { return depth_.bytes() + (color_ ? color_.bytes() : 0); }
  explicit operator bool() const { return static_cast<bool>(framebuffer_); }

 private:
  Texture2D depth_;
  Texture2D color_;
  FramebufferName framebuffer_;
};

}  // namespace skin
