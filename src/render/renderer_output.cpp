// What the renderer hands out after a frame: the final image (read back, or blitted on the GPU),
// the light map, each stage for a StageSink, the cull mask's coverage and its memory. The
// read-backs stall the pipeline; frame execution is in renderer.cpp.
#include "render/renderer.hpp"

#include <memory>

#include "base/image_io.hpp"
#include "gl/program.hpp"
#include "passes/pass_support.hpp"
#include "passes/texture_view_pass.hpp"

namespace skin {

void Renderer::handStage(StageSink& stages, const PlannedPass& pass, int current) const {
  switch (pass.kind) {
    case PassKind::kShadow: {
      RenderTarget view_target(shadow_map_.size(), shadow_map_.size(), formats::kRgba8,
                               DepthAttachment::kNone, "shadow map view");
      if (!view_pass_) view_pass_ = std::make_unique<TextureViewPass>();
      view_pass_->run(shadow_map_.texture(), view_target, true, true);
      dumpStage(stages, "shadow_map.png", view_target, false);
      break;
    }
    case PassKind::kHairShadow: {
      RenderTarget view_target(shadow_map_.size(), shadow_map_.size(), formats::kRgba8,
                               DepthAttachment::kNone, "hair opacity view");
      if (!view_pass_) view_pass_ = std::make_unique<TextureViewPass>();
      view_pass_->run(shadow_map_.hairOpacity(), view_target, false, false);
      dumpStage(stages, "hair_shadow.png", view_target, false);
      break;
    }
    case PassKind::kCull:
      break;
    case PassKind::kIrradiance:
      dumpStage(stages, "lightmap_0_irradiance.png", light_map_[0], true);
      if (stretch_map_) dumpStage(stages, "stretch_map.png", stretch_map_, false);
      break;
    case PassKind::kBlur:
      dumpStage(stages, "lightmap_" + std::to_string(pass.blur_index + 1) + "_blur.png",
                light_map_[current], true);
      if (pass.blur_index + 1 == pass.blur_count) {
        dumpStage(stages, "lightmap_combined.png", stage_sum_[current], true);
      }
      break;
    case PassKind::kFinal:
      stages.stage("final.png", final_target_.width(), final_target_.height(), finalImageRgba8());
      break;
  }
}

double Renderer::cullMaskCoverage() const {
  if (!cull_mask_ || !stretch_map_) return 1.0;
  // Draw white wherever the mask lets a pass through, into a target that shares the mask.
  RenderTarget probe(light_map_[0].width(), light_map_[0].height(), formats::kRgba8,
                     DepthAttachment::kNone, "cull mask probe");
  probe.attachSharedDepth(cull_mask_.name());
  probe.bindForDrawing();
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  Program white("fullscreen.vert", "cull_mask_view.frag");
  VertexArrayName empty = genVertexArray();
  useCullMask(true);
  white.use();
  glBindVertexArray(empty.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  useCullMask(false);
  const auto mask = probe.readRgba8();
  const auto charts = stretch_map_.readRgba8();
  std::size_t covered = 0, kept = 0;
  for (std::size_t i = 0; i < mask.size(); i += 4) {
    if (charts[i + 3] < 128) continue;
    ++covered;
    if (mask[i] > 128) ++kept;
  }
  return covered ? static_cast<double>(kept) / covered : 0.0;
}

void Renderer::dumpStage(StageSink& stages, const std::string& name, const RenderTarget& target,
                         bool light_map) const {
  std::vector<std::uint8_t> pixels;
  if (light_map) {
    pixels = linearToDisplayRgba8(target.readRgbaFloat(), 1.0f / encode_scale_);
  } else {
    pixels = target.readRgba8();
  }
  // Texture rows start at v = 0, which is the top of an image in glTF's convention.
  stages.stage(name, target.width(), target.height(), pixels);
}

std::vector<std::uint8_t> Renderer::finalImageRgba8() const {
  return flipRows(final_target_.readRgba8(), final_target_.width(), final_target_.height(), 4);
}

void Renderer::blitFinalImage(GLuint draw_framebuffer, int width, int height) const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, final_target_.framebuffer());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, draw_framebuffer);
  const int w = final_target_.width(), h = final_target_.height();
  // Both are bottom-up GL images: no flip.
  glBlitFramebuffer(0, 0, w, h, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                    w == width && h == height ? GL_NEAREST : GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_framebuffer);
  checkGl("blit of the final image to framebuffer " + std::to_string(draw_framebuffer));
}

std::vector<float> Renderer::lightMapLinear() const {
  if (plan_.light_map_size == 0) return {};
  std::vector<float> values = slotTarget(final_light_map_).readRgbaFloat();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i % 4 != 3) values[i] /= encode_scale_;
  }
  return values;
}

std::size_t Renderer::renderTargetBytes() const {
  std::size_t total = final_target_.bytes() + final_multisample_.bytes();
  if (shadow_map_) total += shadow_map_.bytes();
  if (cull_mask_) total += cull_mask_.bytes();
  for (const auto& lm : light_map_) {
    if (lm) total += lm.bytes();
  }
  for (const auto& sum : stage_sum_) {
    if (sum) total += sum.bytes();
  }
  if (stretch_map_) total += stretch_map_.bytes();
  return total;
}

}  // namespace skin
