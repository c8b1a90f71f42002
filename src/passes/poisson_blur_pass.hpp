// Paper step 3: one Poisson-disc pass over the light map, radius from the kernel-size map and
// the stretch map; the first pass also dilates across chart borders.
#pragma once

#include <string>

#include "gl/program.hpp"
#include "passes/blur_kernel.hpp"
#include "passes/pass_inputs.hpp"

namespace skin {

struct BlurInputs {
  // Required. mm per texel of the stretch map's own raster, which covers (0,0)..(stretch_size,
  // stretch_size) of it; the pass turns that into mm per uv, so one stretch map serves every
  // level. Looked up nearest at each target texel's centre.
  const Texture2D* stretch_map = nullptr;
  int stretch_size = 0;                        // 0: the stretch map's width
  const Texture2D* kernel_size_map = nullptr;  // null: constant multiplier; a whole texture
  float constant_multiplier = 1.0f;
};

class PoissonBlurPass {
 public:
  // Centre + 32. poisson_blur.frag sizes its tap arrays by MAX_TAPS, defined from this.
  static constexpr int kMaxTaps = 33;
  static std::string maxTapsDefine() { return "MAX_TAPS " + std::to_string(kMaxTaps); }

  // `half_float_target`: the light maps are RGBA16F (the shader then rounds before storing).
  explicit PoissonBlurPass(bool half_float_target);
  // Reads `source`, writes `target` (same size, whole targets). `dilate_texels` > 0 dilates
  // charts by that many texels (the first pass). `cull_mask`: only texels the cull pass kept
  // are written.
  void run(const RenderTarget& source, const RenderTarget& target, const BlurPassKernel& kernel,
           const BlurInputs& inputs, int dilate_texels, bool cull_mask = false) const;
  // The same at a level: reads (0,0)..(source_size, source_size) of `source`, writes
  // (0,0)..(target_size, target_size) of `target`, each a viewport of a possibly larger
  // allocation whose outside is never read. target_size <= source_size; when it is smaller (a
  // pass reading a finer level than it writes) the source is sampled bilinearly at the target
  // texels' centres. Radii stay in mm (the stretch map is per uv): only the texel size changes.
  // `dilate_texels` counts target texels. `cull_mask`: the depth attached to `target` holds a
  // mask of target_size (CullPass::run at that size); coarse levels may run without one.
  void run(const RenderTarget& source, int source_size, const RenderTarget& target, int target_size,
           const BlurPassKernel& kernel, const BlurInputs& inputs, int dilate_texels,
           bool cull_mask = false) const;
  // The same pass, also writing the running weighted sum of stages (d'Eon's combination) to
  // draw buffer 1 of `target`: `previous_sum` plus kernel.stage_weight times this stage, or for
  // the first pass (`previous_sum` null) kernel.source_weight times `source` plus that.
  void runSummed(const RenderTarget& source, const Texture2D* previous_sum,
                 const MrtFramebuffer& target, const BlurPassKernel& kernel,
                 const BlurInputs& inputs, int dilate_texels, bool cull_mask = false) const;
  // The same over (0,0)..(size, size) of `source`, `previous_sum` and `target` (one size: the
  // sum is per texel; the far LOD's reused light map holds it at the frame's base size).
  void runSummed(const RenderTarget& source, const Texture2D* previous_sum,
                 const MrtFramebuffer& target, int size, const BlurPassKernel& kernel,
                 const BlurInputs& inputs, int dilate_texels, bool cull_mask = false) const;

 private:
  void draw(const RenderTarget& source, int source_size, int target_size,
            const Texture2D* previous_sum, bool write_sum, const BlurPassKernel& kernel,
            const BlurInputs& inputs, int dilate_texels, bool cull_mask) const;
  Program program_;
  VertexArrayName empty_vertex_array_;  // core profiles refuse draws with no VAO bound
};

}  // namespace skin
