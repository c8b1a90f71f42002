// `skinrender reference`: a ground-truth image of a scene on the CPU in double precision.
// Irradiance per surface point with ray-cast shadows (plus the scene's unshadowed sky/ground
// ambient times the occlusion map, as the GPU's irradiance pass adds it), diffused over the
// surface with the six-Gaussian skin profile (see surface_diffusion.hpp), then the final
// pass's camera, albedo, specular, tone map and sRGB encoding, so it compares with the GPU
// image pixel for pixel and the difference measures only the diffusion model. Textures are
// sampled trilinearly from a mip chain with the level from ray differentials, as the GPU's
// sampler does. A skin material's kernel-size map scales the profile at each shaded point by
// the GPU blur's multiplier m = red · 255/128 (bilinear at the base level, clamped to the edge,
// at the point's uv0): each Gaussian's variance times m².
//
// Where it deliberately differs from the GPU:
// - shadows are exact visibility by ray casting (shadow rays start outside the surface: see
//   reference_scene.hpp), for every light that casts shadows (the GPU shadows only the first
//   caster, with a shadow map, and only the first 4 lights) -- unless gpu_visibility is set;
// - the specular term of a shadowed light uses the ray-cast visibility at the pixel (the GPU
//   recovers it from the blurred light map);
// - only skin objects are diffused; other objects (hair, eyes) get their own irradiance; hair
//   is translucent: blended over what is behind it, and in shadows a transmittance per layer
//   (the GPU sums the layers' opacities into one map, the hybrid projective approximation);
// - normal maps are ignored: the truth uses the mesh's normals. Kernel-size maps apply always
//   (the GPU's settings can turn them off).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "reference/shadow_visibility.hpp"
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
  // false: the profile as a delta, M = E(p) (`reference --no-scatter`): the same rays and
  // specular, no light moved under the skin. Against it the scattering a technique adds is
  // measured.
  bool scatter = true;
  // true: no specular at all, albedo × diffuse; compare linear_rgb (before tone mapping).
  bool diffuse_only = false;
  // Set: the map's light is shadowed by the GPU's own shadow map evaluated on the CPU, at the
  // surface samples and at the pixels, instead of by rays; every other light is unshadowed,
  // since the GPU shadows only its first caster. Then shadow map vs ray cast cannot enter a
  // comparison with the GPU image.
  std::shared_ptr<const ShadowVisibilityMap> gpu_visibility;
};

inline constexpr std::uint8_t kMaskSkin = 255;
inline constexpr std::uint8_t kMaskThinSkin = 128;

struct ReferenceImage {
  int width = 0;
  int height = 0;
  std::vector<float> linear_rgb;        // before tone mapping, row 0 at the top
  std::vector<std::uint8_t> srgb_rgba;  // what the final pass writes, row 0 at the top
  // kMaskSkin where skin covers the pixel centre with < 2% hair in front, kMaskThinSkin where
  // that skin is thin (kernel-size multiplier ≥ kThinSkinKernelMultiplier: the ears, which the
  // profile reaches through), 0 elsewhere. Nonzero = a head pixel.
  std::vector<std::uint8_t> mask;
  double seconds = 0.0;          // this call's wall time (a cache load when from_cache)
  double compute_seconds = 0.0;  // the computation's wall time, also when cached
  bool from_cache = false;
  std::size_t surface_samples = 0;
  std::uint64_t key = 0;              // referenceKey() of the inputs
  std::string cache_path;             // the file read or written; empty when the cache was not used
  std::vector<std::string> warnings;  // cache trouble: the image is still valid
};

// Throws std::invalid_argument naming the option for sizes or spacings out of range.
ReferenceImage renderReference(const Scene& scene, const ReferenceOptions& options = {});

// FNV-1a over everything the image depends on: geometry, materials and their images (the
// kernel-size map too), lights, ambient, camera, size, every option that changes the image
// (the GPU visibility map's contents included; not threads or the cache directory), the skin
// profile's table and referenceSourceHash(), so a changed reference never reuses a cached one.
std::uint64_t referenceKey(const Scene& scene, const ReferenceOptions& options);

// SHA-256 (64 hex digits) of the reference's sources, computed by CMake at configure time over
// src/reference/*.{hpp,cpp}, src/scene/skin_profile.hpp and src/base/tone_map.hpp; editing
// any of them re-runs the configure step and changes it.
const char* referenceSourceHash();

// $XDG_CACHE_HOME/skin-es, else $HOME/.cache/skin-es, else empty (no cache).
std::string defaultReferenceCacheDir();

}  // namespace skin
