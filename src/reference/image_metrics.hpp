// Error of an image against the reference over a pixel mask (the head's pixels).
//
// compareImages works on 8-bit sRGB values as both images are displayed: RMSE, PSNR and max abs
// error over the RGB channels together (the whole-picture number), PSNR per channel, and SSIM
// (Wang, Bovik, Sheikh & Simoncelli 2004) per channel. SSIM is per channel, not on luminance,
// because luminance weighs green 0.72 and red 0.21: it is nearly blind to the red-only
// scattering a skin renderer is judged on.
//
// scatterErrors works on linear float images: how much of the scattering the physics adds a
// technique adds, per channel, with everything that is not scattering cancelled out.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace skin {

struct ImageErrors {
  std::size_t pixels = 0;    // masked pixels compared
  double rmse = 0.0;         // in 8-bit levels, over R, G, B of the masked pixels
  double psnr_db = 0.0;      // 20 log10(255 / rmse); +infinity for identical images
  double max_abs_error = 0;  // in 8-bit levels, largest over masked pixels and channels
  std::array<double, 3> psnr_channel_db{};  // the same PSNR on R, G and B alone
  // Mean SSIM over masked pixels whose 11x11 window fits the image, on R, G and B alone; NaN
  // when there are none.
  std::array<double, 3> ssim_channel{1.0, 1.0, 1.0};
  double ssim = 1.0;  // the mean of the three channels' SSIM
  std::size_t ssim_pixels = 0;
};

// `a` and `b`: width·height pixels of `channels` (3 or 4; alpha is ignored) bytes, row-major.
// `mask`: width·height bytes, nonzero where a pixel counts; empty means every pixel.
// Throws std::invalid_argument when the sizes do not agree.
ImageErrors compareImages(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                          int width, int height, int channels,
                          const std::vector<std::uint8_t>& mask = {});

// The SSIM map of one colour channel (0 R, 1 G, 2 B) of the 8-bit values: an 11x11 Gaussian
// window with σ = 1.5, C1 = (0.01 · 255)², C2 = (0.03 · 255)². Pixels whose window would leave
// the image are NaN.
std::vector<double> ssimMap(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                            int width, int height, int channels, int channel);

// The scattering error of a technique, per channel c, over the masked pixels:
//   num[c] = ‖(gpu − gpu_plain) − (ref − ref_noscatter)‖₂,  den[c] = ‖ref − ref_noscatter‖₂,
//   error[c] = num[c] / den[c].
// gpu_plain is the same frame without scattering and ref_noscatter the reference with the
// profile as a delta, so whatever both pairs share (visibility, specular, tone) cancels and only
// the scattering each side adds is compared: 0 means the technique adds exactly the physics'
// scattering, 1 means no better than adding none.
struct ScatterErrors {
  std::array<double, 3> error{};  // num / den; NaN where den = 0 or no pixel counted
  // The RMS over the counted pixels of ref − ref_noscatter (linear radiance), den / √N: how
  // much scattering there is to get right. Green's and blue's are small (their scattering is
  // narrow, often sub-pixel), which makes their ratios ill-conditioned.
  std::array<double, 3> denominator_rms{};
  double mean = 0.0;                  // √(Σ_c num²) / √(Σ_c den²); NaN when Σ den² = 0
  std::size_t pixels = 0;             // masked pixels counted
  std::size_t non_finite_pixels = 0;  // masked pixels skipped: a NaN or Inf in any input
};

// All four images: linear RGB, 3 floats per pixel, width·height pixels, row 0 at the top
// (ReferenceImage::linear_rgb's layout). `mask`: width·height bytes, nonzero where a pixel
// counts; empty means every pixel. Throws std::invalid_argument when the sizes do not agree.
ScatterErrors scatterErrors(const std::vector<float>& gpu, const std::vector<float>& gpu_plain,
                            const std::vector<float>& ref, const std::vector<float>& ref_noscatter,
                            int width, int height, const std::vector<std::uint8_t>& mask = {});

}  // namespace skin
