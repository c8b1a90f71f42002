#include "render/frame_plan.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace skin {

const char* passName(PassKind kind) {
  switch (kind) {
    case PassKind::kShadow:
      return "shadow";
    case PassKind::kHairShadow:
      return "hair_shadow";
    case PassKind::kCull:
      return "cull";
    case PassKind::kIrradiance:
      return "irradiance";
    case PassKind::kBlur:
      return "blur";
    case PassKind::kFinal:
      return "final";
  }
  return "?";
}

const char* lodName(LodLevel level) {
  switch (level) {
    case LodLevel::kNear:
      return "near";
    case LodLevel::kMedium:
      return "medium";
    case LodLevel::kFar:
      return "far";
  }
  return "?";
}

SceneSummary summarizeScene(const Scene& scene) {
  SceneSummary summary;
  for (const SceneObject& object : scene.objects) {
    ++summary.objects;
    if (object.role == MeshRole::kSkin) ++summary.skin_objects;
    if (object.role == MeshRole::kHair) ++summary.hair_objects;
  }
  for (const auto& light : scene.lights) summary.has_shadow_light |= light.casts_shadow;
  return summary;
}

LodLevel selectLod(LodLevel previous, double d, const RenderSettings& s) {
  // Never below kMinLodHysteresis: at 0 a head that sits on a threshold flips level with every
  // rounding of its equivalent distance (a kiosk's orbit at a constant distance does that).
  const double h = std::clamp(static_cast<double>(s.lod_hysteresis), kMinLodHysteresis, 0.9);
  const double medium = s.lod_medium_distance_m;
  const double far = std::max(static_cast<double>(s.lod_far_distance_m), medium);
  // Thresholds shifted so that staying at the previous level is favoured.
  auto threshold = [&](double t, LodLevel finer) {
    return static_cast<int>(previous) > static_cast<int>(finer) ? t * (1.0 - h) : t * (1.0 + h);
  };
  if (d > threshold(far, LodLevel::kMedium)) return LodLevel::kFar;
  if (d > threshold(medium, LodLevel::kNear)) return LodLevel::kMedium;
  return LodLevel::kNear;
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
  if (technique == Technique::kTextureSpace && light_map_size > 0) out << " lod " << lodName(lod);
  for (const std::string& note : notes) out << "; " << note;
  return out.str();
}

namespace {

int blurPassesAt(LodLevel lod, const RenderSettings& s) {
  return lod == LodLevel::kNear ? s.blur_passes : std::min(s.blur_passes, s.lod_medium_blur_passes);
}

}  // namespace

FramePlan planFrame(const SceneSummary& scene, const RenderSettings& settings,
                    const FrameView& view) {
  FramePlan plan;
  plan.technique = settings.technique;
  plan.lod = view.lod;
  const bool texture_space =
      settings.technique == Technique::kTextureSpace && scene.skin_objects > 0;
  if (texture_space) plan.light_map_size = settings.light_map_size;
  if (settings.technique == Technique::kTextureSpace && scene.skin_objects == 0) {
    plan.notes.push_back("no texture-space passes: the scene has no skin");
  }

  // Far heads reuse the light map: its shadows are in it, so the shadow map is not needed for
  // them either (specular attenuation comes from the light map too).
  const bool reuse =
      texture_space && view.lod == LodLevel::kFar && view.light_map_valid && !view.refresh_forced;
  const bool culled = settings.cull && !view.head_in_frustum;
  plan.frustum_culled = culled;
  const bool refresh = texture_space && !reuse && !culled;
  const bool direct_shading =
      settings.technique == Technique::kPlain || scene.objects > scene.skin_objects;
  const bool need_shadow =
      scene.has_shadow_light && scene.objects > 0 && !culled && (refresh || direct_shading);
  if (need_shadow) {
    plan.shadow_map_size = settings.shadow_map_size;
    plan.passes.push_back({PassKind::kShadow, settings.shadow_map_size, settings.shadow_map_size});
    if (scene.hair_objects > 0 && settings.hair_shadows) {
      plan.hair_shadow = true;
      plan.passes.push_back(
          {PassKind::kHairShadow, settings.shadow_map_size, settings.shadow_map_size});
    }
  } else if (!scene.has_shadow_light) {
    plan.notes.push_back("no shadow map: no shadow-casting light");
  }
  if (scene.hair_objects == 0 && scene.has_shadow_light)
    plan.notes.push_back("no hair: no hair shadow");

  if (refresh) {
    const int size = settings.light_map_size;
    if (settings.cull) plan.passes.push_back({PassKind::kCull, size, size});
    plan.passes.push_back({PassKind::kIrradiance, size, size});
    const int blurs = blurPassesAt(view.lod, settings);
    for (int i = 0; i < blurs; ++i) {
      const int dilate = (i == 0 && settings.dilation) ? settings.dilation_texels : 0;
      plan.passes.push_back({PassKind::kBlur, size, size, i, dilate, blurs});
    }
    if (blurs == 0) plan.notes.push_back("no blur: 0 blur passes at this level");
  } else if (reuse) {
    plan.light_map_reused = true;
    plan.notes.push_back("far: the previous frame's light map is reused");
  } else if (culled) {
    // Only the cull pass's depth clear: the mask then says "nothing", which later frames and
    // read-backs can rely on.
    if (texture_space)
      plan.passes.push_back({PassKind::kCull, settings.light_map_size, settings.light_map_size});
    plan.notes.push_back("head outside the view frustum: no texture-space shading");
  }
  plan.passes.push_back({PassKind::kFinal, settings.width, settings.height});
  return plan;
}

FramePlan planResources(const SceneSummary& scene, const RenderSettings& settings) {
  FrameView full;
  full.head_in_frustum = true;
  full.lod = LodLevel::kNear;
  full.refresh_forced = true;
  RenderSettings s = settings;
  s.cull = settings.cull;
  return planFrame(scene, s, full);
}

}  // namespace skin
