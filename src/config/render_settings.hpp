// What the user (CLI, board preset, quality switch) asks the renderer for. The frame plan is
// derived from these settings plus the scene; passes never read the settings directly.
#pragma once

#include <string>
#include <vector>

namespace skin {

// texture-space: light map + Poisson blur (the product). plain: direct Lambert, no subsurface
// scattering. preintegrated: Penner & Borshukov's lookup of the same skin profile over
// (N.L, curvature), no light map. All three share the final pass and its specular.
enum class Technique { kTextureSpace, kPlain, kPreintegrated };
enum class LightMapFormatPreference { kAuto, kRgba16f, kRgba8 };
// Which kernel the pre-integrated LUT integrates around its ring. kLineIntegrated: the profile
// integrated along the axis the ring does not curve in, Σ w_i·exp(−x²/2v_i)/√(2πv_i), the
// kernel across a locally cylindrical surface. kRadial: the 2-D profile R(d) itself on the
// 1-D ring (the first LUT; it under-weights the wide red lobes), kept for the bench.
enum class PreintegratedProfile { kLineIntegrated, kRadial };

const char* techniqueName(Technique t);
bool parseTechnique(const std::string& text, Technique* out);
const char* lightMapFormatPreferenceName(LightMapFormatPreference f);
bool parseLightMapFormatPreference(const std::string& text, LightMapFormatPreference* out);

struct RenderSettings {
  Technique technique = Technique::kTextureSpace;
  int width = 800;
  int height = 480;
  int light_map_size = 1024;  // texels per side, square
  LightMapFormatPreference light_map_format = LightMapFormatPreference::kAuto;
  int blur_passes = 4;
  int poisson_taps = 12;  // taps on the disc, the centre tap not counted
  int shadow_map_size = 1024;
  bool dilation = true;     // first blur pass dilates across chart borders
  int dilation_texels = 4;  // how far outside a chart the dilation reaches
  // Scale on the blur radii fitted to the skin profile (1 = physically fitted).
  float blur_radius_scale = 1.0f;
  // Translucent hair shadows: hair cards draw their coloured opacity into the shadow target.
  bool hair_shadows = true;
  // Texture-space early-z culling: texels of back-facing skin (past a margin) and heads outside
  // the view frustum get no irradiance or blur work.
  bool cull = true;
  // Texels stay in the cull mask while dot(N, V) > -cull_margin, so the blur still has data a
  // little past the silhouette: 0.05 is ~3 degrees, ~5 mm of a head's curvature, more than the
  // blur's widest radius (2.9 mm at one pass, kernel multiplier 2 on the ears).
  float cull_margin = 0.05f;
  // Distance LOD (board presets, src/config/): beyond lod_medium_distance_m the blur runs
  // lod_medium_blur_passes; beyond lod_far_distance_m the previous light map is reused. A level
  // is left only once the camera is lod_hysteresis (a fraction of the threshold) back inside it.
  // The defaults lie beyond any kiosk camera distance, i.e. LOD off.
  float lod_medium_distance_m = 1000.0f;
  float lod_far_distance_m = 1000.0f;
  int lod_medium_blur_passes = 4;
  float lod_hysteresis = 0.1f;
  // Samples per pixel of the final pass (1 = no MSAA): silhouettes, the hair cards' edges and
  // the eyes' rims are the only geometric edges in the image, the skin's interior is shaded
  // once per pixel either way. Boards choose it (msaa_samples); --msaa overrides.
  int msaa_samples = 1;
  // The pre-integrated technique's LUT kernel (see PreintegratedProfile).
  PreintegratedProfile preintegrated_profile = PreintegratedProfile::kLineIntegrated;
  // Measurement only (bench, --diffuse-only): the final pass draws albedo × diffuse and no
  // specular, so the diffuse model can be compared alone.
  bool diffuse_only = false;
};

// The sample counts a board file or --msaa may ask for.
bool isValidMsaaSamples(int samples);
// What the context can give for `requested` samples: `requested` itself when its colour format
// supports it, else the largest supported count below it, else 1 (off). `supported` are the
// counts the colour format allows (GlCapabilities::rgba8_sample_counts), ascending.
int fitMsaaSamples(int requested, const std::vector<int>& supported);

}  // namespace skin
