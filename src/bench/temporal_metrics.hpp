// Temporal stability (issue 16): how much more a frame changes from the last than the motion
// explains. A kiosk orbits the head for hours; shadow-map texels swimming over the face, a
// Poisson pattern that moves, or a level-of-detail choice that flips show up as frame-to-frame
// change that a converged render of the same motion does not have.
//
// For a sequence of frames k = 0..N-1 of one motion, per colour channel c and skin pixel p:
//   ΔΔ = (test[k+1] − test[k]) − (reference[k+1] − reference[k])
// where the reference is the same motion rendered much closer to converged (higher shadow-map
// and light-map resolution). Whatever the two share — the camera's own resampling, N·L turning,
// the specular moving — cancels; what is left is the test's change that the motion does not
// explain. CPU only: the images come from whoever rendered them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "scene/scene.hpp"

namespace skin {

struct TemporalErrors {
  // √(mean over skin pixels and frame pairs of ΔΔ²) / mean_radiance, per channel.
  std::array<double, 3> rms_relative{};
  // The 99th percentile of |ΔΔ| over the same samples / mean_radiance: shimmer is local, a
  // few texels swimming hide in an RMS over the whole face.
  std::array<double, 3> p99_relative{};
  // √(mean of (reference[k+1] − reference[k])²) / mean_radiance: how much the motion itself
  // changes the picture, the scale the errors above are small against.
  std::array<double, 3> motion_rms_relative{};
  // The same for the change of the change, (test[k+1] − 2·test[k] + test[k−1]) minus the
  // reference's, over frame triples: a slow, even motion changes every frame alike, so this is
  // what flickers from frame to frame, and a static difference between the two renders (a
  // softer shadow edge that moves with the light) cancels in it, as it does not in ΔΔ.
  std::array<double, 3> flicker_rms_relative{};
  // Each sequence's own change of the change, RMS / mean_radiance: which of the two flickers
  // (a sharper reference aliases more under a moving camera).
  std::array<double, 3> test_flicker_rms_relative{};
  std::array<double, 3> reference_flicker_rms_relative{};
  // The test's mean linear radiance over the counted skin pixels of every frame.
  std::array<double, 3> mean_radiance{};
  std::size_t samples = 0;  // pixel-pairs counted (per channel)
  int pairs = 0;            // frame pairs
};

// One mask per camera, width·height bytes, row 0 at the top: 1 where an opaque skin surface
// is the closest hit at the pixel centre and at its four neighbours' centres (a silhouette or
// the edge of an eye is left out: there a sub-pixel move changes coverage, not shading), with
// under 2% hair in front; 0 elsewhere. Rays through pixel centres, as the CPU reference casts
// them.
std::vector<std::vector<std::uint8_t>> skinPixelMasks(const Scene& scene,
                                                      const std::vector<Camera>& cameras, int width,
                                                      int height);

// `test` and `reference`: N frames each, linear RGB (3 floats per pixel, width·height pixels);
// `masks`: N masks (or one for every frame, when the camera does not move). A pixel counts in
// pair (k, k+1) where both frames' masks are set and every value is finite. Throws
// std::invalid_argument when the counts or sizes disagree.
TemporalErrors temporalErrors(const std::vector<std::vector<float>>& test,
                              const std::vector<std::vector<float>>& reference,
                              const std::vector<std::vector<std::uint8_t>>& masks, int width,
                              int height);

}  // namespace skin
