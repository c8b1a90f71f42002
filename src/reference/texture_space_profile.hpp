// The skin profile applied on the CPU in texture space, to the GPU's own unblurred light map:
// what the blur passes should have produced from the same input, through the same stretch and
// kernel-size maps. Comparing it with the GPU's combined light map (blurError) isolates the
// blur's fit, taps and reconstruction from everything else in the frame (shadows, hair,
// specular, the screen-space lookup).
//
// Layout of every per-texel array: size·size texels, row-major, row 0 at v = 0 (GL order, as
// glReadPixels returns a texture attached to a framebuffer), `channels` floats per texel as
// named on each field.
//
// What "the profile in texture space" means here, matching shaders_es/poisson_blur.frag:
//   - a chart texel is one with light coverage ≥ 0.5 (the irradiance pass's alpha) and stretch
//     coverage ≥ 0.5 (the stretch map's alpha); only chart texels are blurred, and only chart
//     texels are gathered from (the GPU's taps are normalised by the coverage they land on);
//   - at a chart texel t the surface is taken as flat with t's own scale: (su, sv) mm per texel
//     along u and v, and the kernel-size multiplier m(t) widens every Gaussian, variance v_i·m²;
//   - per Gaussian i of skinProfileGaussians(): the normalised sum over chart texels q with
//     |d| ≤ window_sigmas·σ_i·m, d = ((qx − tx)·su, (qy − ty)·sv) mm, of G_i(|d|)·E(q), and the
//     result is Σ_i w_i · that, per channel. Each Gaussian is normalised on its own (its weights
//     over the chart texels it reaches sum to 1), so light is neither gained nor lost at chart
//     borders, as on the GPU. A Gaussian narrower than a texel reaches only t itself and passes
//     E(t) through: stage 0 is the unblurred light, unchanged.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace skin {

// A light map as floats with its coverage divided out.
struct LightMapTexels {
  int size = 0;
  std::vector<float> rgb;       // 3 per texel, unpremultiplied
  std::vector<float> coverage;  // 1 per texel: the light map's alpha
};

struct TextureProfileOptions {
  int threads = 2;             // rows are shared among this many std::threads
  double window_sigmas = 3.0;  // each Gaussian is cut at this many σ (the GPU's taps reach ~3σ)
};

// Nonzero at chart texels: light coverage ≥ 0.5 and stretch coverage ≥ 0.5.
std::vector<std::uint8_t> chartTexels(const LightMapTexels& light,
                                      const std::vector<float>& stretch_coverage);

// The profile applied to `unblurred` at every chart texel, 3 floats per texel; texels off the
// charts keep their input value (the GPU leaves them alone too).
//   mm_per_texel_uv: 2 per texel, mm per texel along u and v, decoded from the stretch map
//     (exp2(encoded · 20 − 10));
//   stretch_coverage: 1 per texel, the stretch map's alpha;
//   kernel_multiplier: 1 per texel, the kernel-size map at the texel's centre, decoded
//     (red · 255 / 128); empty means 1 everywhere (no kernel-size map).
// Throws std::invalid_argument when the sizes do not agree or a scale is not positive.
//
// Cost: per chart texel, Σ_i (2·R_i + 1)² products of a precomputed weight and a texel, R_i the
// Gaussian's reach in texels. The 2-D Gaussian factorises, exp(−(dx²su² + dy²sv²)/2v) =
// f(dx)·g(dy), so each texel computes two 1-D tables per Gaussian and no exp per tap.
std::vector<float> applySkinProfileInTextureSpace(const LightMapTexels& unblurred,
                                                  const std::vector<float>& mm_per_texel_uv,
                                                  const std::vector<float>& stretch_coverage,
                                                  const std::vector<float>& kernel_multiplier,
                                                  const TextureProfileOptions& options = {});

struct BlurErrors {
  // Per channel ‖gpu − cpu‖₂ / ‖cpu‖₂ over the counted texels; NaN where ‖cpu‖ = 0.
  std::array<double, 3> relative_l2{};
  std::size_t texels = 0;             // chart texels counted
  std::size_t non_finite_texels = 0;  // chart texels skipped: a NaN or Inf in either image
};

// `cpu_blurred` (applySkinProfileInTextureSpace's result) against the GPU's combined light map
// `gpu_combined`, both 3 floats per texel, over the texels where `chart_mask` is nonzero.
// Throws std::invalid_argument when the sizes do not agree.
BlurErrors blurError(const std::vector<float>& cpu_blurred, const std::vector<float>& gpu_combined,
                     const std::vector<std::uint8_t>& chart_mask);

}  // namespace skin
