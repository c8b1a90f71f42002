// Runs frame plans: owns the scene's GPU resources, the render targets and the passes.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/render_settings.hpp"
#include "gl/capabilities.hpp"
#include "gl/mesh_buffer.hpp"
#include "gl/pass_timer.hpp"
#include "gl/texture.hpp"
#include "passes/blur_kernel.hpp"
#include "passes/pass_inputs.hpp"
#include "passes/shadow_pass.hpp"
#include "render/frame_plan.hpp"
#include "render/gpu_scene.hpp"
#include "render/stage_sink.hpp"
#include "render/view_culling.hpp"
#include "scene/scene.hpp"

namespace skin {

class HairShadowPass;
class CullPass;
class IrradiancePass;
class StretchMapPass;
class PoissonBlurPass;
class FinalPass;
struct FinalInputs;
class TextureViewPass;

// The technique one scene object is drawn with. Under texture_space, skin with a light-map
// unwrap gets the texture-space passes and skin without one (a glTF mesh with no UVs) the
// pre-integrated LUT, which needs no light map; under plain and preintegrated all skin gets the
// global technique. Hair and opaque parts (eyes, teeth) are direct Lambert: plain.
Technique objectTechnique(const SceneObject& object, Technique global);

struct ObjectTechnique {
  std::size_t object = 0;  // index into the scene's objects
  std::string name;        // the object's mesh name
  MeshRole role = MeshRole::kSkin;
  Technique technique = Technique::kTextureSpace;
};

// How many objects each technique drew.
struct TechniqueCounts {
  int texture_space = 0;
  int preintegrated = 0;
  int plain = 0;
  void add(Technique technique);
};

struct FrameStats {
  int frame = 0;
  std::vector<PassTiming> passes;  // in execution order
  double gpu_ms = 0.0;             // sum of the passes
  double cpu_ms = 0.0;             // wall time of renderFrame, glFinish included
  LodLevel lod = LodLevel::kNear;
  bool light_map_reused = false;
  bool frustum_culled = false;
  // Fraction of the light map's chart texels that survived culling this frame (1 without
  // culling, 0 when nothing texture-space ran). Estimated on the CPU from the skin triangles'
  // facing and UV areas; cullMaskCoverage() reads the real mask back.
  double texel_fraction = 1.0;
  double equivalent_distance_m = 0.0;
  TechniqueCounts techniques;  // per object: Renderer::objectTechniques()
};

class Renderer {
 public:
  Renderer(const GlCapabilities& caps, const Scene& scene, const RenderSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Runs one frame; when `stages` is given, hands it every stage of the frame (read back, so it
  // stalls the pipeline).
  FrameStats renderFrame(StageSink* stages = nullptr);

  // The final image, RGBA8 sRGB, row 0 at the top.
  std::vector<std::uint8_t> finalImageRgba8() const;
  // Copies the final image into framebuffer `draw_framebuffer` (0: the window or GBM surface)
  // over (0, 0)..(width, height), scaled with linear filtering when the sizes differ, on the
  // GPU: a display needs no read-back. Leaves GL_FRAMEBUFFER bound to `draw_framebuffer`.
  void blitFinalImage(GLuint draw_framebuffer, int width, int height) const {
    blitFinalImage(draw_framebuffer, 0, 0, width, height);
  }
  // The same into the rectangle (x, y)..(x + width, y + height) of `draw_framebuffer`.
  void blitFinalImage(GLuint draw_framebuffer, int x, int y, int width, int height) const;
  // The light map the final pass sampled, linear irradiance RGBA (alpha = coverage), row 0 =
  // v = 0. Empty for the plain technique.
  std::vector<float> lightMapLinear() const;

  // --- Measurement read-backs (the bench's accuracy measures; each stalls the pipeline) ---
  // The last frame's final pass drawn once more, single-sampled, into a float target: linear
  // RGB, 3 floats per pixel, row 0 at the top, before tone mapping and encoding (the
  // background is the linear clear colour); `diffuse_only` leaves the specular out. Throws
  // GlError when the context has no float colour attachments.
  std::vector<float> finalImageLinear(bool diffuse_only) const;
  // From the next refresh on, keep a copy of the unblurred light map (stage 0: the irradiance
  // pass's output), read back right after the irradiance pass.
  void keepUnblurredLightMap(bool keep) { keep_unblurred_ = keep; }
  // That copy: linear irradiance RGBA (alpha = coverage), row 0 = v = 0; empty when none kept.
  const std::vector<float>& unblurredLightMapLinear() const { return unblurred_light_map_; }
  struct StretchReadback {
    int size = 0;
    std::vector<float> mm_per_texel_uv;  // 2 per texel: mm per texel along u and along v
    std::vector<float> coverage;         // 1 per texel: 1 on a chart, else 0
  };
  // The stretch map the blur scales its discs by, decoded; empty (size 0) without one.
  StretchReadback stretchMapDecoded() const;
  // The kernel-size multiplier the blur applies at each light-map texel's centre (the first
  // skin object's kernel-size map, bilinear, red · 255/128), row 0 = v = 0; empty when the
  // blur uses the constant 1.
  std::vector<float> kernelMultiplierPerTexel() const;
  struct ShadowReadback {
    int light = -1;                   // index into the scene's lights of the shadow caster
    glm::dmat4 world_to_shadow{1.0};  // world (m) -> shadow texture coordinates (÷ w)
    int size = 0;
    // The lookups' offset along the surface normal before projecting (against acne): the
    // GPU looks the shadow up at position + normal · normal_offset_m.
    double normal_offset_m = 0.0;
    std::vector<float> depth;             // size², row 0 = GL's bottom row, as stored
    std::vector<float> hair_opacity_rgb;  // 3 · size², empty without hair shadows
  };
  // The shadow map of the last frame that rendered one; empty when the plan has none.
  std::optional<ShadowReadback> shadowMapReadback() const;

  // The plan of the last frame (before the first frame: the plan at full quality).
  const FramePlan& plan() const { return plan_; }
  const TextureFormat& lightMapFormat() const { return *light_map_format_; }
  const char* timingMethod() const { return timer_.method(); }
  const std::vector<BlurPassKernel>& blurKernels() const { return kernels_; }
  std::size_t renderTargetBytes() const;
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Which technique each scene object is drawn with (objectTechnique()), in scene order.
  const std::vector<ObjectTechnique>& objectTechniques() const { return object_techniques_; }
  const TechniqueCounts& techniqueCounts() const { return technique_counts_; }
  // Samples per pixel the final pass draws with, as the driver allocated them (1: no MSAA,
  // asked for or fallen back to; warnings() then says why).
  int msaaSamples() const { return final_multisample_ ? final_multisample_.samples() : 1; }
  // The fraction of the light map's texels the blur works on: chart texels plus the dilation
  // ring around them (the stretch map's coverage). Empty without a stretch map (no light map
  // or no blur pass).
  std::optional<double> chartFill() const { return chart_fill_; }

  // Replaces the scene's lights / camera between frames. New lights force a light-map
  // refresh on the next frame, whatever the LOD.
  void setLights(const std::vector<DirectionalLight>& lights);
  void setCamera(const Camera& camera);
  const Camera& camera() const { return scene_.camera; }
  const std::vector<DirectionalLight>& lights() const { return scene_.lights; }

  // Read-back of the cull mask of the last refresh: the fraction of chart texels it kept
  // (for tests and --dump-dir; stalls the pipeline).
  double cullMaskCoverage() const;
  // World-space centre and radius of the skin, as used for framing, culling and LOD.
  glm::dvec3 headCenter() const { return head_center_; }
  double headRadius() const { return head_radius_; }

 private:
  // Which of the ping-ponged light maps, or of their stage sums, holds the result so far.
  struct LightMapSlot {
    int index = 0;
    bool stage_sum = false;
  };
  void allocateTargets();
  // The final image, drawn multisampled where settings and context allow.
  void allocateFinalTarget();
  void prepareDraws();
  // Fills lighting_; the projection of the first shadow caster (identity without one).
  ShadowProjection fitLights();
  FrameView viewForThisFrame(double* equivalent_distance);
  // Reads the stretch map's coverage back once (setup only): the cull pass's static ring
  // geometry and chart_fill_.
  void measureCharts();
  // Per skin draw, the triangles with a vertex that can face the camera: the culled passes
  // rasterize only those (the cull mask still decides per texel).
  void updateFacingTriangles();
  // What the final pass reads, with `light_map` as its light map: the frame's draw and the
  // linear redraw share it.
  FinalInputs finalInputs(LightMapSlot light_map, bool diffuse_only) const;
  void runPass(const PlannedPass& pass, bool cull, bool clear_mask_only, LightMapSlot& current);
  void handStage(StageSink& stages, const PlannedPass& pass, int current) const;
  void dumpStage(StageSink& stages, const std::string& name, const RenderTarget& target,
                 bool light_map) const;
  const RenderTarget& slotTarget(LightMapSlot slot) const {
    return slot.stage_sum ? stage_sum_[slot.index] : light_map_[slot.index];
  }

  GlCapabilities caps_;
  RenderSettings settings_;
  Scene scene_;
  std::vector<ObjectTechnique> object_techniques_;  // before summary_, which counts them
  TechniqueCounts technique_counts_;
  SceneSummary summary_;
  FramePlan plan_;
  PassTimer timer_;  // built before the scene upload, as it always was: it runs a warm-up query
  GpuScene gpu_scene_;
  LodLevel lod_ = LodLevel::kNear;
  bool light_map_valid_ = false;     // a refresh has completed
  bool light_map_complete_ = false;  // ... and it was not culled (safe to reuse from any view)
  bool refresh_forced_ = true;
  glm::dmat4 head_view_projection_{1.0};
  const TextureFormat* light_map_format_;
  float encode_scale_ = 1.0f;
  glm::dvec3 head_center_{0.0};
  double head_radius_ = 0.1;

  std::vector<MeshDraw> all_draws_;
  std::vector<MeshPlacement> placements_;  // of all_draws_, for the CPU culling estimates
  // The draws the texture-space passes rasterize: skin with a light-map unwrap, under
  // texture_space (objectTechnique()).
  std::vector<MeshDraw> skin_draws_;
  std::vector<std::size_t> skin_objects_;               // scene object of each skin draw
  std::vector<TriangleSubset> facing_triangles_;        // per skin draw, refilled on culled frames
  std::vector<std::vector<char>> thin_vertices_;        // per scene object (thinVertices)
  std::vector<TriangleSubset> never_culled_triangles_;  // per scene object, uploaded once
  FacingTriangleSelector facing_selector_;              // kept: no allocation per frame
  TexelFractionEstimate texel_fraction_;                // the skin's chart triangles
  std::vector<MeshDraw> hair_draws_;
  Lighting lighting_;
  glm::vec3 camera_position_head_{0.0f};

  std::unique_ptr<ShadowPass> shadow_pass_;
  std::unique_ptr<HairShadowPass> hair_shadow_pass_;
  std::unique_ptr<CullPass> cull_pass_;
  std::unique_ptr<IrradiancePass> irradiance_pass_;
  std::unique_ptr<StretchMapPass> stretch_pass_;
  std::unique_ptr<PoissonBlurPass> blur_pass_;
  std::unique_ptr<FinalPass> final_pass_;
  mutable std::unique_ptr<TextureViewPass> view_pass_;

  DepthTarget shadow_map_;
  RenderTarget light_map_[2];  // ping-pong; [0] receives the irradiance
  // The running weighted sum of blur stages, ping-ponged with the light maps: blur_output_[i]
  // writes light_map_[i] and stage_sum_[i] in one draw. The final pass reads the last sum.
  RenderTarget stage_sum_[2];
  MrtFramebuffer blur_output_[2];
  RenderTarget stretch_map_;
  DepthBuffer cull_mask_;                       // shared depth of both light maps
  std::vector<BlurPassKernel> medium_kernels_;  // for the medium LOD's pass count
  RenderTarget final_target_;  // single-sample: what read-back, blits and dumps see
  // When MSAA is on, the final pass draws here (final_target_.drawThrough) and the samples
  // are resolved into final_target_ at the end of the pass, every frame.
  MultisampleFramebuffer final_multisample_;
  std::optional<double> chart_fill_;
  std::vector<BlurPassKernel> kernels_;
  Texture2D preintegrated_lut_;
  glm::vec2 lut_curvature_range_{0.0f, 1.0f};
  LightMapSlot final_light_map_;  // what the final pass of the last refresh sampled
  int frame_ = 0;
  bool keep_unblurred_ = false;
  std::vector<float> unblurred_light_map_;  // decoded, when keep_unblurred_
  glm::dmat4 world_to_shadow_{1.0};         // of the current lights (prepareDraws)
  double shadow_normal_offset_m_ = 0.0;
  std::vector<std::string> warnings_;
};

}  // namespace skin
