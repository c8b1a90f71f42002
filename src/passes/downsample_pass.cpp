#include "passes/downsample_pass.hpp"

#include "passes/pass_inputs.hpp"
#include "passes/pass_support.hpp"

namespace skin {

DownsamplePass::DownsamplePass(bool half_float_target)
    : program_("fullscreen.vert", "downsample.frag", lightMapStoreDefines(half_float_target)),
      empty_vertex_array_(genVertexArray()) {}

void DownsamplePass::run(const RenderTarget& source, int source_size,
                         const RenderTarget& target) const {
  if (source_size < 2 || source_size % 2 != 0 || source_size > source.width() ||
      source_size > source.height()) {
    throw GlError("downsample pass: source size " + std::to_string(source_size) +
                  " is not even or does not fit its " + std::to_string(source.width()) + "x" +
                  std::to_string(source.height()) + " allocation");
  }
  const int target_size = source_size / 2;
  target.bindForDrawing(target_size, target_size);
  useCullMask(false);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  program_.use();
  source.texture().bind(unit::kSource);
  program_.set("u_source", unit::kSource);
  glBindVertexArray(empty_vertex_array_.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  checkGl("downsample pass (" + std::to_string(source_size) + " -> " + std::to_string(target_size) +
          ")");
}

}  // namespace skin
