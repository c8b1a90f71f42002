// `skinrender reference`: a ground-truth image of a scene on the CPU in double precision.
// Irradiance per surface point with ray-cast shadows (plus the scene's unshadowed sky/ground
// ambient times the occlusion map, as the GPU's irradiance pass adds it), diffused over the
// surface with the six-Gaussian skin profile (see surface_diffusion.hpp), then the final
// pass's camera, albedo,
// specular, tone map and sRGB encoding, so it compares with the GPU image pixel for pixel and
// the difference measures only the diffusion model. Textures are sampled trilinearly from a mip
// chain with the level from ray differentials, as the GPU's sampler does.
//
// Where it deliberately differs from the GPU:
// - shadows are exact visibility by ray casting, for every light that casts shadows (the GPU
//   shadows only the first caster, with a shadow map, and only the first 4 lights);
// - the specular term of a shadowed light uses the ray-cast visibility at the pixel (the GPU
//   recovers it from the blurred light map);
// - only skin objects are diffused; other objects (hair, eyes) get their own irradiance; hair
//   is translucent: blended over what is behind it, and in shadows a transmittance per layer
//   (the GPU sums the layers' opacities into one map, the hybrid projective approximation);
// - normal maps and kernel-size maps are ignored: the truth uses the mesh's normals and one
//   profile everywhere.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.hpp"

namespace skin {

struct ReferenceOptions {
  int width = 800;
  int height = 480;
  // Defaults from a convergence study on the default head at 800x480: against 0.12 mm spacing
  // with every Gaussian gathered to 4σ, they differ by 0.2 RMSE (62 dB PSNR) in 8-bit sRGB;
  // 0.4 mm with the two narrowest Gaussians as a delta gives 57 dB in 60% of the time.
  double sample_spacing_mm = 0.3;    // surface samples for the diffusion gather
  double cutoff_sigmas = 3.0;        // each Gaussian's gather radius
  double delta_variance_mm2 = 0.01;  // Gaussians at most this wide act as a delta
  int threads = 2;
  std::string cache_dir;  // empty: defaultReferenceCacheDir()
  bool use_cache = true;
  glm::vec3 background{0.02f, 0.02f, 0.025f};  // linear, as the final pass clears
  float exposure = 1.0f;
};

struct ReferenceImage {
  int width = 0;
  int height = 0;
  std::vector<float> linear_rgb;        // before tone mapping, row 0 at the top
  std::vector<std::uint8_t> srgb_rgba;  // what the final pass writes, row 0 at the top
  std::vector<std::uint8_t> mask;  // 255 where skin covers the pixel centre, < 2% hair in front
  double seconds = 0.0;            // this call's wall time (a cache load when from_cache)
  double compute_seconds = 0.0;    // the computation's wall time, also when cached
  bool from_cache = false;
  std::size_t surface_samples = 0;
  std::uint64_t key = 0;              // referenceKey() of the inputs
  std::string cache_path;             // the file read or written; empty when the cache was not used
  std::vector<std::string> warnings;  // cache trouble: the image is still valid
};

// Throws std::invalid_argument naming the option for sizes or spacings out of range.
ReferenceImage renderReference(const Scene& scene, const ReferenceOptions& options = {});

// FNV-1a over everything the image depends on: geometry, materials and their images, lights,
// ambient, camera, size and the reference's own parameters (not threads or the cache
// directory).
std::uint64_t referenceKey(const Scene& scene, const ReferenceOptions& options);

// $XDG_CACHE_HOME/skin-es, else $HOME/.cache/skin-es, else empty (no cache).
std::string defaultReferenceCacheDir();

}  // namespace skin
