// Which passes a frame runs, at which sizes, and why. Derived from the scene and the settings
// alone, so it can be printed and tested without a GL context (scene -> plan -> passes).
#pragma once

#include <string>
#include <vector>

#include "render/render_settings.hpp"

namespace skin {

enum class PassKind { kShadow, kIrradiance, kBlur, kFinal };
const char* passName(PassKind kind);  // the names --stats-json uses

struct PlannedPass {
  PassKind kind;
  int width = 0;
  int height = 0;
  int blur_index = -1;    // 0-based, blur passes only
  int dilate_texels = 0;  // > 0 on the blur pass that dilates
};

// What the plan needs to know about the scene.
struct SceneSummary {
  int skin_objects = 0;
  int objects = 0;
  bool has_shadow_light = false;
};

struct FramePlan {
  Technique technique = Technique::kTextureSpace;
  int light_map_size = 0;   // 0 when no light map is needed
  int shadow_map_size = 0;  // 0 when no shadow map is needed
  std::vector<PlannedPass> passes;
  std::vector<std::string> notes;  // why a pass is absent, e.g. "no shadow-casting light"

  int count(PassKind kind) const;
  std::string describe() const;
};

FramePlan planFrame(const SceneSummary& scene, const RenderSettings& settings);

}  // namespace skin
