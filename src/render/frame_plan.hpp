// Which passes a frame runs, at which sizes, and why. Derived from the scene summary, the
// settings and the frame's view state alone, so it can be printed and tested without a GL
// context (scene -> plan -> passes).
#pragma once

#include <string>
#include <vector>

#include "config/render_settings.hpp"
#include "render/view_culling.hpp"  // equivalentDistance(), the metres of the LOD thresholds
#include "scene/scene.hpp"

namespace skin {

enum class PassKind { kShadow, kHairShadow, kCull, kIrradiance, kBlur, kFinal };
const char* passName(PassKind kind);  // the names --stats-json uses

struct PlannedPass {
  PassKind kind;
  int width = 0;
  int height = 0;
  int blur_index = -1;    // 0-based, blur passes only
  int dilate_texels = 0;  // > 0 on the blur pass that dilates
  int blur_count = 0;     // blur passes only: how many this frame runs (selects the fitted kernels)
};

// What the plan needs to know about the scene.
struct SceneSummary {
  int skin_objects = 0;
  int objects = 0;
  int hair_objects = 0;
  bool has_shadow_light = false;
};
SceneSummary summarizeScene(const Scene& scene);

// Distance LOD: full work, fewer blur passes, or reuse of the previous frame's light map.
enum class LodLevel { kNear = 0, kMedium = 1, kFar = 2 };
const char* lodName(LodLevel level);

// The LOD for a head whose projected size equals that of the reference head at
// `equivalent_distance_m` (see equivalentDistance()), given the level of the previous frame
// (hysteresis: a level is left towards the cheaper one only past threshold * (1 + h), and back
// only inside threshold * (1 - h)).
// The hysteresis is at least kMinLodHysteresis whatever the settings say, so a distance that
// jitters by less than that around a threshold never flips the level (and the blur-pass count
// that follows from it).
inline constexpr double kMinLodHysteresis = 0.01;
LodLevel selectLod(LodLevel previous, double equivalent_distance_m, const RenderSettings& settings);

// What this frame knows about the view, computed by the renderer from the camera.
struct FrameView {
  bool head_in_frustum = true;
  LodLevel lod = LodLevel::kNear;
  bool light_map_valid = false;  // a complete light map from an earlier frame exists
  bool refresh_forced = true;    // first frame, or lights/quality changed since the last refresh
};

struct FramePlan {
  Technique technique = Technique::kTextureSpace;
  int light_map_size = 0;   // 0 when no light map is needed
  int shadow_map_size = 0;  // 0 when no shadow map is needed
  bool hair_shadow = false;
  LodLevel lod = LodLevel::kNear;
  bool light_map_reused = false;  // the final pass samples the previous frame's light map
  bool frustum_culled = false;
  std::vector<PlannedPass> passes;
  std::vector<std::string> notes;  // why a pass is absent, e.g. "no shadow-casting light"

  int count(PassKind kind) const;
  bool has(PassKind kind) const { return count(kind) > 0; }
  std::string describe() const;
};

// The resources a scene and settings need at most (sizes of every target); a frame's plan
// never uses more.
FramePlan planResources(const SceneSummary& scene, const RenderSettings& settings);
FramePlan planFrame(const SceneSummary& scene, const RenderSettings& settings,
                    const FrameView& view);

}  // namespace skin
