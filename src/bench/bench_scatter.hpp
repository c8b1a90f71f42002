// The bench's accuracy measures that isolate scattering (issue 13): everything here compares the
// diffuse light a configuration adds with the diffuse light the physics adds, on the same
// visibility, so shadow-map against ray-cast differences, hair, specular and tone mapping
// cannot speak for or against the scattering.
//
// - scatter_error[c] = ‖(gpu − gpu_plain) − (ref_v − ref_v,noscatter)‖₂ / ‖ref_v −
// ref_v,noscatter‖₂
//   over the head's skin pixels (hair-covered and `opaque` pixels excluded, the reference's mask)
//   of diffuse-only linear float images: gpu_plain is the plain technique with the same shadow
//   map, ref_v the CPU reference on the GPU's own shadow visibility (its shadow map read back and
//   evaluated with the same PCF), ref_v,noscatter the same with the profile as a delta. One
//   gpu_plain / ref_v / ref_v,noscatter per shadow configuration of the sweep, computed once.
// - blur_error[c]: the profile applied on the CPU (through the same stretch and kernel-size maps)
//   to the GPU's own unblurred light map against the GPU's combined light map, relative L2 over
//   chart texels: the fit, the taps and the reconstruction, nothing else.
// - edge_*: builtin:slab rendered with the row's settings; across its straight shadow edge the
//   scattered irradiance is E(x) = Σ w_i Φ((x − x₀)/σ_i). At screen resolution the GPU's edge is
//   compared with E convolved with the shadow map's PCF (a box one projected shadow texel wide)
//   and the light map's bilinear reconstruction (texel²/6 per axis); at light-map resolution
//   (the combined light map at texel centres) with E convolved with the PCF box only.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "bench/bench_sweep.hpp"
#include "gl/capabilities.hpp"
#include "reference/reference_renderer.hpp"
#include "reference/shadow_visibility.hpp"
#include "render/renderer.hpp"
#include "scene/scene.hpp"

namespace skin {

// The renderer's shadow map read back, as the reference evaluates it.
std::shared_ptr<const ShadowVisibilityMap> gpuShadowVisibility(const Renderer& renderer);

class AccuracyProbe {
 public:
  // `reference`: the head's reference as the bench computes it (size, spacing, cache); the
  // probe's references add diffuse-only and their visibility to it.
  AccuracyProbe(const GlCapabilities& caps, const Scene& head, const ReferenceOptions& reference,
                std::function<void(const std::string&)> on_message = {});

  // scatter_* and blur_error of `row` from `renderer`, which rendered the head with `settings`
  // (its last frame is redrawn diffuse-only; for blur_error one more frame is rendered).
  void measureHead(Renderer& renderer, const RenderSettings& settings, BenchRow* row);
  // edge_* of `row`: builtin:slab rendered with `settings`.
  void measureSlab(const RenderSettings& settings, BenchRow* row);
  // The report's edge_width_model_mm and reference_edge_error (the ray-cast reference of
  // builtin:slab against E(x)).
  void measureReferenceEdge(BenchReport* report);

 private:
  struct Baseline {
    std::vector<float> gpu_plain;
    ReferenceImage ref;                    // on the GPU's visibility
    ReferenceImage ref_noscatter;          // the same, the profile as a delta
    std::vector<std::uint8_t> sheet_mask;  // 1 on ref's kMaskSkin pixels (thin skin left out)
  };
  const Baseline& baselineFor(const RenderSettings& settings);

  GlCapabilities caps_;
  const Scene& head_;
  Scene slab_;
  ReferenceOptions reference_;  // diffuse-only, visibility ray-cast
  std::function<void(const std::string&)> on_message_;
  // By what decides the shadow: shadow-map size and hair shadows.
  std::map<std::tuple<int, bool>, Baseline> baselines_;
};

}  // namespace skin
