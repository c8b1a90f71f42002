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
  target.bindForDrawing();
  draw(source, nullptr, false, kernel, inputs, dilate_texels, cull_mask);
}

void PoissonBlurPass::runSummed(const RenderTarget& source, const Texture2D* previous_sum,
                                const MrtFramebuffer& target, const BlurPassKernel& kernel,
                                const BlurInputs& inputs, int dilate_texels, bool cull_mask) const {
  target.bindForDrawing();
  draw(source, previous_sum, true, kernel, inputs, dilate_texels, cull_mask);
}

void PoissonBlurPass::draw(const RenderTarget& source, const Texture2D* previous_sum,
                           bool write_sum, const BlurPassKernel& kernel, const BlurInputs& inputs,
                           int dilate_texels, bool cull_mask) const {
  if (kernel.taps.size() > static_cast<std::size_t>(kMaxTaps)) {
    throw GlError("poisson blur: " + std::to_string(kernel.taps.size()) +
                  " taps exceed the shader's " + std::to_string(kMaxTaps));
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
  const glm::vec2 texel_size(1.0f / source.width(), 1.0f / source.height());
  program_.set("u_texel_size", texel_size);
  program_.set("u_radius_mm_texel_size", kernel.radius_mm * texel_size);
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
