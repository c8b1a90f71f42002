#include "passes/poisson_blur_pass.hpp"

#include <algorithm>

#include "passes/pass_support.hpp"

namespace skin {

PoissonBlurPass::PoissonBlurPass(bool half_float_target)
    : program_("fullscreen.vert", "poisson_blur.frag",
               lightMapStoreDefines(half_float_target, {maxTapsDefine()})),
      empty_vertex_array_(genVertexArray()) {}

void PoissonBlurPass::run(const RenderTarget& source, const RenderTarget& target,
                          const BlurPassKernel& kernel, const BlurInputs& inputs, int dilate_texels,
                          bool cull_mask) const {
  run(source, source.width(), target, target.width(), kernel, inputs, dilate_texels, cull_mask);
}

void PoissonBlurPass::run(const RenderTarget& source, int source_size, const RenderTarget& target,
                          int target_size, const BlurPassKernel& kernel, const BlurInputs& inputs,
                          int dilate_texels, bool cull_mask) const {
  if (target_size > source_size) {
    throw GlError("poisson blur: target level " + std::to_string(target_size) +
                  " is finer than its source " + std::to_string(source_size));
  }
  target.bindForDrawing(target_size, target_size);
  draw(source, source_size, target_size, nullptr, false, kernel, inputs, dilate_texels, cull_mask);
}

void PoissonBlurPass::runSummed(const RenderTarget& source, const Texture2D* previous_sum,
                                const MrtFramebuffer& target, const BlurPassKernel& kernel,
                                const BlurInputs& inputs, int dilate_texels, bool cull_mask) const {
  target.bindForDrawing();
  draw(source, source.width(), target.width(), previous_sum, true, kernel, inputs, dilate_texels,
       cull_mask);
}

void PoissonBlurPass::runSummed(const RenderTarget& source, const Texture2D* previous_sum,
                                const MrtFramebuffer& target, int size,
                                const BlurPassKernel& kernel, const BlurInputs& inputs,
                                int dilate_texels, bool cull_mask) const {
  target.bindForDrawing(size, size);
  draw(source, size, size, previous_sum, true, kernel, inputs, dilate_texels, cull_mask);
}

void PoissonBlurPass::draw(const RenderTarget& source, int source_size, int target_size,
                           const Texture2D* previous_sum, bool write_sum,
                           const BlurPassKernel& kernel, const BlurInputs& inputs,
                           int dilate_texels, bool cull_mask) const {
  if (kernel.taps.size() > static_cast<std::size_t>(kMaxTaps)) {
    throw GlError("poisson blur: " + std::to_string(kernel.taps.size()) +
                  " taps exceed the shader's " + std::to_string(kMaxTaps));
  }
  if (source_size <= 0 || source_size > source.width() || source_size > source.height()) {
    throw GlError("poisson blur: source level " + std::to_string(source_size) +
                  " does not fit its " + std::to_string(source.width()) + "x" +
                  std::to_string(source.height()) + " allocation");
  }
  const int stretch_size =
      inputs.stretch_size > 0 ? inputs.stretch_size : inputs.stretch_map->width();
  if (stretch_size > inputs.stretch_map->width()) {
    throw GlError("poisson blur: stretch size " + std::to_string(stretch_size) +
                  " exceeds the stretch map's " + std::to_string(inputs.stretch_map->width()));
  }
  useCullMask(cull_mask);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  program_.use();
  source.texture().bind(unit::kSource);
  inputs.stretch_map->bind(unit::kStretch);
  program_.set("u_source", unit::kSource);
  program_.set("u_stretch", unit::kStretch);
  program_.set("u_kernel_size", unit::kKernelSize);
  program_.set("u_use_kernel_map", inputs.kernel_size_map ? 1 : 0);
  if (inputs.kernel_size_map) inputs.kernel_size_map->bind(unit::kKernelSize);
  program_.set("u_constant_multiplier", inputs.constant_multiplier);
  program_.set("u_tap_count", static_cast<int>(kernel.taps.size()));
  program_.setArray("u_taps", kernel.taps);
  program_.setArray("u_tap_weights", kernel.weights);
  program_.set("u_radius_mm", kernel.radius_mm);
  // Used uv (0..1 over the used square) -> the source's texture coordinates.
  const glm::vec2 source_allocation(static_cast<float>(source.width()),
                                    static_cast<float>(source.height()));
  const glm::vec2 source_scale = static_cast<float>(source_size) / source_allocation;
  program_.set("u_same_size", source_size == target_size ? 1 : 0);
  program_.set("u_target_size", target_size);
  program_.set("u_frag_to_used_uv", glm::vec2(1.0f / static_cast<float>(target_size)));
  program_.set("u_frag_to_source_uv", source_scale / static_cast<float>(target_size));
  program_.set("u_source_uv_min", 0.5f / source_allocation);
  program_.set("u_source_uv_max", (static_cast<float>(source_size) - 0.5f) / source_allocation);
  program_.set("u_stretch_size", static_cast<float>(stretch_size));
  program_.set("u_radius_mm_texel_size",
               kernel.radius_mm * source_scale / static_cast<float>(stretch_size));
  program_.set("u_dilate", dilate_texels > 0 ? 1 : 0);
  program_.set("u_dilate_texels", std::min(dilate_texels, 16));
  program_.set("u_write_sum", write_sum ? 1 : 0);
  program_.set("u_first_stage", previous_sum ? 0 : 1);
  program_.set("u_sum_source", unit::kStageSum);
  if (previous_sum) previous_sum->bind(unit::kStageSum);
  program_.set("u_source_weight", kernel.source_weight);
  program_.set("u_stage_weight", kernel.stage_weight);
  glBindVertexArray(empty_vertex_array_.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  useCullMask(false);
  checkGl("poisson blur pass");
}

}  // namespace skin
