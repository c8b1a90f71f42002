#include "render/frame_plan.hpp"

#include <algorithm>
#include <sstream>

namespace skin {

const char* passName(PassKind kind) {
  switch (kind) {
    case PassKind::kShadow:
      return "shadow";
    case PassKind::kIrradiance:
      return "irradiance";
    case PassKind::kBlur:
      return "blur";
    case PassKind::kFinal:
      return "final";
  }
  return "?";
}

int FramePlan::count(PassKind kind) const {
  return static_cast<int>(std::count_if(passes.begin(), passes.end(),
                                        [kind](const PlannedPass& p) { return p.kind == kind; }));
}

std::string FramePlan::describe() const {
  std::ostringstream out;
  out << techniqueName(technique) << ":";
  for (const PlannedPass& p : passes) {
    out << " " << passName(p.kind);
    if (p.kind == PassKind::kBlur) out << "#" << p.blur_index << (p.dilate_texels ? "+dilate" : "");
    out << "(" << p.width << "x" << p.height << ")";
  }
  for (const std::string& note : notes) out << "; " << note;
  return out.str();
}

FramePlan planFrame(const SceneSummary& scene, const RenderSettings& settings) {
  FramePlan plan;
  plan.technique = settings.technique;
  if (scene.has_shadow_light && scene.objects > 0) {
    plan.shadow_map_size = settings.shadow_map_size;
    plan.passes.push_back({PassKind::kShadow, settings.shadow_map_size, settings.shadow_map_size});
  } else {
    plan.notes.push_back("no shadow map: no shadow-casting light");
  }
  const bool texture_space = settings.technique == Technique::kTextureSpace;
  if (texture_space && scene.skin_objects > 0) {
    const int size = settings.light_map_size;
    plan.light_map_size = size;
    plan.passes.push_back({PassKind::kIrradiance, size, size});
    for (int i = 0; i < settings.blur_passes; ++i) {
      const int dilate = (i == 0 && settings.dilation) ? settings.dilation_texels : 0;
      plan.passes.push_back({PassKind::kBlur, size, size, i, dilate});
    }
    if (settings.blur_passes == 0) plan.notes.push_back("no blur: 0 blur passes asked for");
  } else if (texture_space) {
    plan.notes.push_back("no texture-space passes: the scene has no skin");
  }
  plan.passes.push_back({PassKind::kFinal, settings.width, settings.height});
  return plan;
}

}  // namespace skin
