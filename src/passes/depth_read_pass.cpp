#include "passes/depth_read_pass.hpp"

#include "passes/pass_inputs.hpp"

namespace skin {

DepthReadPass::DepthReadPass()
    : program_("fullscreen.vert", "depth_read.frag", {}), empty_vertex_array_(genVertexArray()) {}

std::vector<float> DepthReadPass::read(const DepthTarget& shadow_map) const {
  const int size = shadow_map.size();
  const RenderTarget packed(size, size, formats::kRgba8, DepthAttachment::kNone,
                            "shadow depth read-back", {GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE});
  packed.bindForDrawing();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  program_.use();
  shadow_map.texture().bind(unit::kSource);
  // A depth texture read through a plain sampler must not compare (GLES 3.0 §3.8.16: the
  // result is undefined otherwise); the shadow lookups need the comparison back afterwards.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_NONE);
  program_.set("u_depth", unit::kSource);
  glBindVertexArray(empty_vertex_array_.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  checkGl("depth read pass");
  const std::vector<std::uint8_t> bytes = packed.readRgba8();
  std::vector<float> depth(static_cast<std::size_t>(size) * size);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const std::uint32_t bits = bytes[4 * i] | (bytes[4 * i + 1] << 8) | (bytes[4 * i + 2] << 16);
    depth[i] = static_cast<float>(bits / 16777215.0);
  }
  return depth;
}

std::vector<float> DepthReadPass::readHairOpacity(const DepthTarget& shadow_map) {
  if (!shadow_map.hasHairOpacity()) return {};
  const int size = shadow_map.size();
  const std::size_t texels = static_cast<std::size_t>(size) * size;
  std::vector<std::uint8_t> bytes(4 * texels);
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_map.framebuffer());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  checkGl("glReadPixels(hair opacity)");
  std::vector<float> rgb(3 * texels);
  for (std::size_t i = 0; i < texels; ++i) {
    for (int c = 0; c < 3; ++c) rgb[3 * i + c] = bytes[4 * i + c] / 255.0f;
  }
  return rgb;
}

}  // namespace skin
