// Error of an image against the reference over a pixel mask (the head's pixels), on 8-bit
// sRGB values as both images are displayed: RMSE, PSNR and max abs error over the RGB
// channels, and SSIM (Wang, Bovik, Sheikh & Simoncelli 2004) on luminance.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace skin {

struct ImageErrors {
  std::size_t pixels = 0;    // masked pixels compared
  double rmse = 0.0;         // in 8-bit levels, over R, G, B of the masked pixels
  double psnr_db = 0.0;      // 20 log10(255 / rmse); +infinity for identical images
  double max_abs_error = 0;  // in 8-bit levels, largest over masked pixels and channels
  double ssim = 1.0;         // mean SSIM over masked pixels whose 11x11 window fits the
                             // image; NaN when there are none
  std::size_t ssim_pixels = 0;
};

// `a` and `b`: width·height pixels of `channels` (3 or 4; alpha is ignored) bytes, row-major.
// `mask`: width·height bytes, nonzero where a pixel counts; empty means every pixel.
// Throws std::invalid_argument when the sizes do not agree.
ImageErrors compareImages(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                          int width, int height, int channels,
                          const std::vector<std::uint8_t>& mask = {});

// The SSIM map on luminance Y = 0.2126 R + 0.7152 G + 0.0722 B of the 8-bit values: an 11x11
// Gaussian window with σ = 1.5, C1 = (0.01 · 255)², C2 = (0.03 · 255)². Pixels whose window
// would leave the image are NaN.
std::vector<double> ssimMap(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                            int width, int height, int channels);

}  // namespace skin
