// What the renderer hands out after a frame: the final image (read back, or blitted on the GPU),
// the light map, each stage for a StageSink, the cull mask's coverage and its memory. The
// read-backs stall the pipeline; frame execution is in renderer.cpp.
#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "base/image_io.hpp"
#include "gl/program.hpp"
#include "passes/depth_read_pass.hpp"
#include "passes/final_pass.hpp"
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

void Renderer::blitFinalImage(GLuint draw_framebuffer, int x, int y, int width, int height) const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, final_target_.framebuffer());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, draw_framebuffer);
  const int w = final_target_.width(), h = final_target_.height();
  // Both are bottom-up GL images: no flip.
  glBlitFramebuffer(0, 0, w, h, x, y, x + width, y + height, GL_COLOR_BUFFER_BIT,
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

namespace skin {

std::vector<float> Renderer::finalImageLinear(bool diffuse_only) const {
  const TextureFormat* format = caps_.float_render_targets        ? &formats::kRgba32f
                                : caps_.half_float_render_targets ? &formats::kRgba16f
                                                                  : nullptr;
  if (!format) {
    throw GlError("linear final image: the context has no float colour attachments");
  }
  const RenderTarget target(settings_.width, settings_.height, *format,
                            DepthAttachment::kRenderbuffer24, "final image (linear)");
  FinalInputs inputs = finalInputs(final_light_map_, diffuse_only);
  inputs.linear_output = true;
  final_pass_->run(target, all_draws_, lighting_, inputs);
  const std::vector<float> rgba = target.readRgbaFloat();
  const int w = settings_.width, h = settings_.height;
  std::vector<float> rgb(static_cast<std::size_t>(w) * h * 3);
  for (int row = 0; row < h; ++row) {
    const std::size_t src_row = static_cast<std::size_t>(h - 1 - row) * w;  // GL is bottom-up
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        rgb[(static_cast<std::size_t>(row) * w + x) * 3 + c] = rgba[(src_row + x) * 4 + c];
      }
    }
  }
  return rgb;
}

Renderer::StretchReadback Renderer::stretchMapDecoded() const {
  StretchReadback result;
  if (!stretch_map_) return result;
  result.size = stretch_map_.width();
  const std::vector<float> encoded = stretch_map_.readRgbaFloat();
  const std::size_t texels = encoded.size() / 4;
  result.mm_per_texel_uv.resize(2 * texels);
  result.coverage.resize(texels);
  for (std::size_t i = 0; i < texels; ++i) {
    // As poisson_blur.frag decodes it: exp2(encoded · 20 − 10) mm per texel.
    for (int k = 0; k < 2; ++k) {
      result.mm_per_texel_uv[2 * i + k] = std::exp2(encoded[4 * i + k] * 20.0f - 10.0f);
    }
    result.coverage[i] = encoded[4 * i + 3] >= 0.5f ? 1.0f : 0.0f;
  }
  return result;
}

std::vector<float> Renderer::kernelMultiplierPerTexel() const {
  if (plan_.light_map_size == 0 || !gpu_scene_.kernelSizeMap()) return {};
  // The map the GPU uploaded: the first unwrapped skin object's (GpuScene picks the same one).
  const Image* map = nullptr;
  for (const SceneObject& object : scene_.objects) {
    if (object.role == MeshRole::kSkin && hasLightMapUnwrap(object) &&
        object.material.kernel_size_map) {
      map = &*object.material.kernel_size_map;
      break;
    }
  }
  if (!map || map->empty()) return {};
  const int size = plan_.light_map_size;
  std::vector<float> multiplier(static_cast<std::size_t>(size) * size);
  // GL_LINEAR with CLAMP_TO_EDGE at each light-map texel's centre, as the blur samples it.
  const auto red = [&](int x, int y) {
    x = std::clamp(x, 0, map->width - 1);
    y = std::clamp(y, 0, map->height - 1);
    return map->at(x, y, 0) / 255.0;
  };
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double fx = (x + 0.5) / size * map->width - 0.5;
      const double fy = (y + 0.5) / size * map->height - 0.5;
      const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
      const double ax = fx - x0, ay = fy - y0;
      const double r = (1 - ay) * ((1 - ax) * red(x0, y0) + ax * red(x0 + 1, y0)) +
                       ay * ((1 - ax) * red(x0, y0 + 1) + ax * red(x0 + 1, y0 + 1));
      multiplier[static_cast<std::size_t>(y) * size + x] = static_cast<float>(r * 255.0 / 128.0);
    }
  }
  return multiplier;
}

std::optional<Renderer::ShadowReadback> Renderer::shadowMapReadback() const {
  if (!shadow_map_ || lighting_.shadow_light < 0) return std::nullopt;
  ShadowReadback result;
  result.light = lighting_.shadow_light;
  result.world_to_shadow = world_to_shadow_;
  result.size = shadow_map_.size();
  result.normal_offset_m = shadow_normal_offset_m_;
  result.depth = DepthReadPass().read(shadow_map_);
  result.hair_opacity_rgb = DepthReadPass::readHairOpacity(shadow_map_);
  return result;
}

}  // namespace skin
