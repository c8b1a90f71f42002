// Temporal stability on the GPU (issue 16): a slow camera orbit and, separately, a slow turn of
// the key light, each rendered twice — with the settings under test and with a reference that
// has the light map and the shadow map `reference_scale` times finer (and no culling) — and
// compared frame to frame on skin pixels (temporal_metrics.hpp). What the reference changes is
// what the motion explains; the rest is shimmer.
#pragma once

#include <string>
#include <vector>

#include "bench/temporal_metrics.hpp"
#include "config/board_config.hpp"
#include "config/render_settings.hpp"
#include "gl/capabilities.hpp"
#include "scene/scene.hpp"

namespace skin {

enum class TemporalMotion { kCameraOrbit, kLightRotation };
const char* temporalMotionName(TemporalMotion motion);  // "orbit", "light"

struct TemporalOptions {
  int frames = 10;          // frames of the motion: frames - 1 pairs
  double step_deg = 0.5;    // per frame: the camera's orbit, or the key light's turn, about +Y
  int reference_scale = 4;  // the reference's light-map and shadow-map sizes, × the test's
  // Frames rendered at the first pose before the sequence, so per-frame state (the LOD's
  // hysteresis, a reused light map) is what a running kiosk has.
  int warmup = 1;
};

// `settings` with the light map and the shadow map `scale` times finer (as far as the context
// allows: GL_MAX_TEXTURE_SIZE) and culling off: the same technique, passes and taps, closer
// to converged in everything that resamples.
RenderSettings temporalReferenceSettings(const RenderSettings& settings, const GlCapabilities& caps,
                                         int scale);

// One motion rendered with `settings`: linear RGB images (Renderer::finalImageLinear, with
// specular, before tone mapping) and the camera of each frame. Frame k is the start pose
// (the scene's framing) turned by k · step_deg: the camera about the head's centre, or the
// first shadow-casting light (else the first light) about the world's vertical.
struct MotionFrames {
  std::vector<std::vector<float>> images;
  std::vector<Camera> cameras;
};
MotionFrames renderMotion(const GlCapabilities& caps, const Scene& scene,
                          const RenderSettings& settings, TemporalMotion motion,
                          const TemporalOptions& options);

struct TemporalMeasure {
  TemporalErrors errors;
  RenderSettings reference;  // what the reference ran with
  double seconds = 0.0;      // both sequences and the masks
};
// Renders `motion` with `settings` and with temporalReferenceSettings, masks the skin
// (skinPixelMasks on the reference's cameras) and compares.
TemporalMeasure measureTemporalStability(const GlCapabilities& caps, const Scene& scene,
                                         const RenderSettings& settings, TemporalMotion motion,
                                         const TemporalOptions& options);

// A row of the bench's temporal-stability section.
struct TemporalRow {
  std::string config;  // a preset's name, or "plain" (the anchor preset's settings, Lambert)
  TemporalMotion motion = TemporalMotion::kCameraOrbit;
  std::string error;  // non-empty: the row could not run
  int light_map_size = 0;
  int shadow_map_size = 0;
  int reference_light_map_size = 0;
  int reference_shadow_map_size = 0;
  TemporalErrors errors;
  double seconds = 0.0;
  bool ok() const { return error.empty(); }
};

}  // namespace skin
