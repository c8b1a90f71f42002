#include "render/renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

#include "config/board_config.hpp"
#include "passes/cull_pass.hpp"
#include "passes/final_pass.hpp"
#include "passes/hair_shadow_pass.hpp"
#include "passes/irradiance_pass.hpp"
#include "passes/poisson_blur_pass.hpp"
#include "passes/preintegrated_lut.hpp"
#include "passes/shadow_pass.hpp"
#include "passes/stretch_map_pass.hpp"
#include "passes/texture_view_pass.hpp"

namespace skin {

Technique objectTechnique(const SceneObject& object, Technique global) {
  if (object.role != MeshRole::kSkin) return Technique::kPlain;
  if (global == Technique::kTextureSpace && !hasLightMapUnwrap(object)) {
    return Technique::kPreintegrated;
  }
  return global;
}

void TechniqueCounts::add(Technique technique) {
  switch (technique) {
    case Technique::kTextureSpace:
      ++texture_space;
      break;
    case Technique::kPreintegrated:
      ++preintegrated;
      break;
    case Technique::kPlain:
      ++plain;
      break;
  }
}

namespace {

std::vector<ObjectTechnique> objectTechniquesOf(const Scene& scene, Technique global) {
  std::vector<ObjectTechnique> techniques;
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& object = scene.objects[o];
    techniques.push_back({o, object.mesh->name, object.role, objectTechnique(object, global)});
  }
  return techniques;
}

TechniqueCounts countTechniques(const std::vector<ObjectTechnique>& techniques) {
  TechniqueCounts counts;
  for (const ObjectTechnique& t : techniques) counts.add(t.technique);
  return counts;
}

// The plan counts as skin only what the texture-space passes draw. Skin drawn pre-integrated
// is shaded in the final pass like the eyes, with the shadow map: under texture_space, skin
// without an unwrap needs the shadow map on every frame (reused far frames included) and,
// alone, no light map at all; under preintegrated, a scene of skin alone still gets its
// shadow map.
SceneSummary summaryFor(const Scene& scene, const TechniqueCounts& techniques) {
  SceneSummary summary = summarizeScene(scene);
  summary.skin_objects = techniques.texture_space;
  return summary;
}

}  // namespace

Renderer::Renderer(const GlCapabilities& caps, const Scene& scene, const RenderSettings& settings)
    : caps_(caps),
      settings_(settings),
      scene_(scene),
      object_techniques_(objectTechniquesOf(scene, settings.technique)),
      technique_counts_(countTechniques(object_techniques_)),
      summary_(summaryFor(scene, technique_counts_)),
      // Targets and passes for the most this scene and these settings can ask of a frame; the
      // per-frame plans (culling, LOD, reuse) only ever leave work out.
      plan_(planResources(summary_, settings)),
      timer_(caps),
      gpu_scene_(scene, plan_.technique == Technique::kTextureSpace) {
  // Light-map format: half float keeps irradiance above 1 and the blur's low bits; RGBA8 is
  // what every GLES 3.0 GPU can render to.
  const bool want_float = settings.light_map_format != LightMapFormatPreference::kRgba8;
  if (want_float && caps.half_float_render_targets) {
    light_map_format_ = &formats::kRgba16f;
  } else {
    if (settings.light_map_format == LightMapFormatPreference::kRgba16f) {
      warnings_.push_back(
          "light map: RGBA16F asked for, but the context has neither "
          "EXT_color_buffer_half_float nor EXT_color_buffer_float: using RGBA8");
    }
    light_map_format_ = &formats::kRgba8;
    encode_scale_ = 0.25f;  // RGBA8 stores irradiance / 4: headroom to 4x normal incidence
  }
  const BoundingSphere head = headBoundingSphere(scene);
  head_center_ = head.center;
  head_radius_ = head.radius_m;

  final_pass_ = std::make_unique<FinalPass>();
  // Also under texture_space when some skin has no unwrap (objectTechnique()).
  if (settings.technique == Technique::kPreintegrated || technique_counts_.preintegrated > 0) {
    // Built at start-up from the same six Gaussians the blur is fitted to.
    PreintegratedLutOptions lut_options;
    lut_options.profile = settings.preintegrated_profile;
    const PreintegratedLut lut = buildPreintegratedLut(lut_options);
    // Half floats: ES 3.0 filters RGBA16F in core, and 8 bits (steps of 1/255) are as large as
    // green's and blue's whole wrap on a 15 mm sphere (0.008 at N·L = 0).
    const std::vector<std::uint16_t> texels = lut.toRgba16f();
    preintegrated_lut_ = Texture2D(lut.width, lut.height, formats::kRgba16f, texels.data(),
                                   {GL_LINEAR, GL_LINEAR, GL_CLAMP_TO_EDGE}, "pre-integrated LUT");
    lut_curvature_range_ = glm::vec2(static_cast<float>(lut.min_curvature_per_mm),
                                     static_cast<float>(lut.max_curvature_per_mm));
  }
  // Thin skin (render/view_culling.hpp) is kept by the cull pass whatever its facing.
  thin_vertices_.resize(scene_.objects.size());
  never_culled_triangles_.resize(scene_.objects.size());
  for (std::size_t o = 0; o < scene_.objects.size(); ++o) {
    const SceneObject& object = scene_.objects[o];
    if (!settings_.cull || object_techniques_[o].technique != Technique::kTextureSpace ||
        !object.material.kernel_size_map) {
      continue;  // only the cull mask and its texel-fraction estimate use them
    }
    thin_vertices_[o] = thinVertices(object.mesh, &*object.material.kernel_size_map);
    const std::vector<std::uint32_t> thin = thinTriangles(object.mesh, thin_vertices_[o]);
    if (!thin.empty()) never_culled_triangles_[o].upload(thin);
  }
  allocateTargets();
  prepareDraws();
  if (stretch_map_) {
    stretch_pass_->run(stretch_map_, skin_draws_);
    measureCharts();
  }
  // The skin's chart triangles, for the per-frame texel-fraction estimate.
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    if (object_techniques_[o].technique == Technique::kTextureSpace) {
      texel_fraction_.addMesh(scene.objects[o].mesh, o, thin_vertices_[o]);
    }
  }
}

void Renderer::allocateFinalTarget() {
  // The resolver fits msaa_samples to the context; a renderer built from unfitted settings
  // (tests, a preset change) is fitted here, the same way.
  int samples = fitMsaaSamples(settings_.msaa_samples, caps_.rgba8_sample_counts);
  if (samples != settings_.msaa_samples) {
    GpuLimits limits;
    limits.max_samples = caps_.max_samples;
    limits.color_sample_counts = caps_.rgba8_sample_counts;
    warnings_.push_back("final image: " + std::to_string(settings_.msaa_samples) +
                        " samples asked for, " + sampleCountsText(limits) + ": using " +
                        std::to_string(samples));
  }
  if (samples > 1) {
    std::string error;
    final_multisample_ = MultisampleFramebuffer::create(
        settings_.width, settings_.height, GL_RGBA8, samples, "final image (multisampled)", &error);
    if (!final_multisample_) {
      warnings_.push_back("final image: " + std::to_string(samples) + "x MSAA unavailable (" +
                          error + "): using 1 sample");
      samples = 1;
    }
  }
  // Multisampled, the depth test runs on the samples' own depth: the resolved target needs none.
  final_target_ = RenderTarget(
      settings_.width, settings_.height, formats::kRgba8,
      samples > 1 ? DepthAttachment::kNone : DepthAttachment::kRenderbuffer24, "final image");
  if (final_multisample_) final_target_.drawThrough(final_multisample_.framebuffer());
}

void Renderer::allocateTargets() {
  allocateFinalTarget();
  if (plan_.shadow_map_size > 0) {
    shadow_pass_ = std::make_unique<ShadowPass>();
    shadow_map_ = DepthTarget(plan_.shadow_map_size, plan_.hair_shadow, "shadow map");
    if (plan_.hair_shadow) hair_shadow_pass_ = std::make_unique<HairShadowPass>();
  }
  if (plan_.light_map_size == 0) return;
  const int size = plan_.light_map_size;
  irradiance_pass_ = std::make_unique<IrradiancePass>(light_map_format_ == &formats::kRgba16f);
  stretch_pass_ = std::make_unique<StretchMapPass>();
  for (int i = 0; i < 2; ++i) {
    light_map_[i] = RenderTarget(size, size, *light_map_format_, DepthAttachment::kNone,
                                 "light map " + std::to_string(i));
  }
  if (settings_.cull) {
    cull_pass_ = std::make_unique<CullPass>();
    cull_mask_ = DepthBuffer(size, size, "light-map cull mask");
    for (auto& lm : light_map_) lm.attachSharedDepth(cull_mask_.name());
  }
  if (!plan_.has(PassKind::kBlur)) return;
  blur_pass_ = std::make_unique<PoissonBlurPass>(light_map_format_ == &formats::kRgba16f);
  kernels_ =
      fitBlurKernels(settings_.blur_passes, settings_.poisson_taps, settings_.blur_radius_scale);
  const int medium = std::min(settings_.blur_passes, settings_.lod_medium_blur_passes);
  medium_kernels_ = fitBlurKernels(medium, settings_.poisson_taps, settings_.blur_radius_scale);
  stretch_map_ = RenderTarget(size, size, formats::kRgba8, DepthAttachment::kNone, "stretch map",
                              {GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE});
  for (int i = 0; i < 2; ++i) {
    stage_sum_[i] = RenderTarget(size, size, *light_map_format_, DepthAttachment::kNone,
                                 "blur stage sum " + std::to_string(i));
    blur_output_[i] =
        MrtFramebuffer(light_map_[i].texture(), stage_sum_[i].texture(),
                       cull_mask_ ? cull_mask_.name() : 0, "blur output " + std::to_string(i));
  }
}

void Renderer::measureCharts() {
  const int size = stretch_map_.width();
  const int reach = settings_.dilation ? settings_.dilation_texels : 0;
  // One read-back, at setup only: the stretch map is built once per light-map size.
  const std::vector<bool> chart = chartTexelsFromAlpha(stretch_map_.readRgba8(), size);
  const std::vector<DilationRingSpan> ring = dilationRingSpans(chart, size, reach);
  std::size_t filled = static_cast<std::size_t>(std::count(chart.begin(), chart.end(), true));
  for (const DilationRingSpan& s : ring) filled += static_cast<std::size_t>(s.x1 - s.x0 + 1);
  chart_fill_ = static_cast<double>(filled) / (static_cast<double>(size) * size);
  if (!cull_pass_) return;
  std::vector<CullPass::RingSpan> spans;
  spans.reserve(ring.size());
  for (const DilationRingSpan& s : ring) spans.push_back({s.y, s.x0, s.x1});
  cull_pass_->setDilationRing(spans, size);
}

Renderer::~Renderer() = default;

void Renderer::setLights(const std::vector<DirectionalLight>& lights) {
  scene_.lights = lights;
  refresh_forced_ = true;
  prepareDraws();
}

void Renderer::setCamera(const Camera& camera) {
  scene_.camera = camera;
  prepareDraws();
}

ShadowProjection Renderer::fitLights() {
  // The first shadow caster owns the shadow map.
  lighting_ = Lighting{};
  ShadowProjection shadow;
  for (const DirectionalLight& light : scene_.lights) {
    if (lighting_.count >= kMaxLights) {
      warnings_.push_back("lights: only the first " + std::to_string(kMaxLights) + " are used");
      break;
    }
    const int i = lighting_.count++;
    const float len = glm::length(light.direction);
    lighting_.direction[i] = len > 0.0f ? light.direction / len : glm::vec3(0.0f);
    lighting_.radiance[i] = light.color * light.intensity;
    if (light.casts_shadow && lighting_.shadow_light < 0 && shadow_map_) {
      lighting_.shadow_light = i;
      shadow = fitShadowProjection(lighting_.direction[i], head_radius_, shadow_map_.size());
    }
  }
  if (lighting_.shadow_light >= 0) {
    lighting_.shadow_map = &shadow_map_;
    lighting_.hair_shadow = shadow_map_.hasHairOpacity();
  }
  // The head frame keeps world orientation, so the ambient's world `up` is its up there too.
  lighting_.ambient = scene_.ambient;
  const float up_length = glm::length(scene_.ambient.up);
  lighting_.ambient.up = up_length > 0.0f ? scene_.ambient.up / up_length : glm::vec3(0.0f);
  return shadow;
}

void Renderer::prepareDraws() {
  DrawTransforms transforms;
  transforms.world_to_head = glm::translate(glm::dmat4(1.0), -head_center_);
  transforms.shadow = fitLights();
  world_to_shadow_ = transforms.shadow.head_to_shadow * transforms.world_to_head;
  shadow_normal_offset_m_ = kShadowNormalOffsetTexels * transforms.shadow.texel_m;
  const Camera& camera = scene_.camera;
  const glm::dvec3 eye = glm::dvec3(camera.position) - head_center_;
  const glm::dvec3 target = glm::dvec3(camera.target) - head_center_;
  camera_position_head_ = glm::vec3(eye);
  const glm::dmat4 view = glm::lookAt(eye, target, glm::dvec3(camera.up));
  const double aspect = static_cast<double>(settings_.width) / settings_.height;
  const glm::dmat4 projection =
      glm::perspective(glm::radians(static_cast<double>(camera.vertical_fov_deg)), aspect,
                       static_cast<double>(camera.near_m), static_cast<double>(camera.far_m));
  head_view_projection_ = projection * view;
  transforms.head_to_clip = head_view_projection_;
  all_draws_.clear();
  placements_.clear();
  skin_draws_.clear();
  hair_draws_.clear();
  skin_objects_.clear();
  for (std::size_t index = 0; index < gpu_scene_.size(); ++index) {
    const bool texture_space = object_techniques_[index].technique == Technique::kTextureSpace;
    const MeshDraw draw =
        gpu_scene_.draw(index, transforms, texture_space && plan_.light_map_size > 0);
    all_draws_.push_back(draw);
    placements_.push_back({draw.object_to_head, draw.normal_matrix});
    if (texture_space) {
      skin_draws_.push_back(draw);
      if (index < never_culled_triangles_.size()) {
        skin_draws_.back().never_culled_triangles = &never_culled_triangles_[index];
      }
      skin_objects_.push_back(index);
    }
    if (draw.role == MeshRole::kHair) hair_draws_.push_back(draw);
  }
}

FrameView Renderer::viewForThisFrame(double* equivalent_distance) {
  const HeadView head =
      viewOfHead(head_view_projection_, glm::dvec3(camera_position_head_), head_radius_,
                 static_cast<double>(scene_.camera.vertical_fov_deg));
  *equivalent_distance = head.equivalent_distance_m;
  FrameView view;
  view.head_in_frustum = head.in_frustum;
  view.lod = selectLod(lod_, head.equivalent_distance_m, settings_);
  view.light_map_valid = light_map_valid_ && light_map_complete_;
  view.refresh_forced = refresh_forced_;
  return view;
}

void Renderer::updateFacingTriangles() {
  facing_triangles_.resize(skin_draws_.size());
  for (std::size_t d = 0; d < skin_draws_.size(); ++d) {
    const std::size_t object = skin_objects_[d];
    facing_triangles_[d].upload(facing_selector_.select(
        scene_.objects[object].mesh, placements_[object], camera_position_head_,
        settings_.cull_margin, thin_vertices_[object]));
    skin_draws_[d].facing_triangles = &facing_triangles_[d];
  }
}

FrameStats Renderer::renderFrame(StageSink* stages) {
  const double start = nowMs();
  FrameStats stats;
  stats.frame = frame_++;
  const FrameView view = viewForThisFrame(&stats.equivalent_distance_m);
  plan_ = planFrame(summary_, settings_, view);
  lod_ = view.lod;
  stats.lod = plan_.lod;
  stats.light_map_reused = plan_.light_map_reused;
  stats.frustum_culled = plan_.frustum_culled;
  stats.techniques = technique_counts_;
  const bool refresh = plan_.has(PassKind::kIrradiance);
  // A refresh that leads into reuse must be complete: far frames may later be seen from any
  // side, so the first far frame refreshes without culling.
  const bool cull = cull_pass_ && refresh && plan_.lod != LodLevel::kFar;
  const bool clear_mask_only = cull_pass_ && plan_.frustum_culled;
  if (!refresh) {
    stats.texel_fraction = 0.0;
  } else {
    stats.texel_fraction =
        cull ? texel_fraction_.fraction(placements_, camera_position_head_, settings_.cull_margin)
             : 1.0;
  }
  if (cull) updateFacingTriangles();

  LightMapSlot current = final_light_map_;
  for (const PlannedPass& pass : plan_.passes) {
    if (pass.kind == PassKind::kCull && !cull && !clear_mask_only) continue;
    timer_.begin(passName(pass.kind));
    runPass(pass, cull, clear_mask_only, current);
    timer_.end();
    if (stages) handStage(*stages, pass, current.index);
  }
  if (refresh) {
    light_map_valid_ = true;
    light_map_complete_ = !cull;
    refresh_forced_ = false;
  }
  final_light_map_ = current;
  stats.passes = timer_.collect();
  for (const auto& p : stats.passes) stats.gpu_ms += p.ms;
  glFinish();
  stats.cpu_ms = nowMs() - start;
  return stats;
}

FinalInputs Renderer::finalInputs(LightMapSlot light_map, bool diffuse_only) const {
  FinalInputs inputs;
  if (plan_.light_map_size > 0) {
    inputs.light_map = &slotTarget(light_map).texture();
    inputs.light_map_decode = 1.0f / encode_scale_;
  }
  inputs.camera_position_head = camera_position_head_;
  inputs.diffuse_only = diffuse_only;
  if (preintegrated_lut_) {
    inputs.preintegrated_lut = &preintegrated_lut_;
    inputs.lut_curvature_range_per_mm = lut_curvature_range_;
  }
  return inputs;
}

void Renderer::runPass(const PlannedPass& pass, bool cull, bool clear_mask_only,
                       LightMapSlot& current) {
  switch (pass.kind) {
    case PassKind::kShadow:
      shadow_pass_->run(shadow_map_, all_draws_);
      break;
    case PassKind::kHairShadow:
      hair_shadow_pass_->run(shadow_map_, hair_draws_);
      break;
    case PassKind::kCull:
      if (clear_mask_only) {
        cull_pass_->run(light_map_[0], {}, false, camera_position_head_, settings_.cull_margin);
      } else {
        cull_pass_->run(light_map_[0], skin_draws_, static_cast<bool>(stretch_map_),
                        camera_position_head_, settings_.cull_margin);
      }
      break;
    case PassKind::kIrradiance:
      // Both light maps start the refresh empty, so no blur tap reads an older frame's texel.
      light_map_[1].bindForDrawing();
      glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      if (const int blurs = plan_.count(PassKind::kBlur); blurs > 0) {
        // The sum the final pass will read: its culled texels must hold no older frame
        // either (bilinear lookups at the silhouette reach them). The other sum is only
        // read where the pass before wrote it.
        stage_sum_[blurs % 2].bindForDrawing();
        glClear(GL_COLOR_BUFFER_BIT);
      }
      irradiance_pass_->run(light_map_[0], skin_draws_, lighting_, encode_scale_, cull);
      current = {0, false};
      if (keep_unblurred_) {
        unblurred_light_map_ = light_map_[0].readRgbaFloat();
        for (std::size_t i = 0; i < unblurred_light_map_.size(); ++i) {
          if (i % 4 != 3) unblurred_light_map_[i] /= encode_scale_;
        }
      }
      break;
    case PassKind::kBlur: {
      BlurInputs inputs;
      inputs.stretch_map = &stretch_map_.texture();
      inputs.kernel_size_map = gpu_scene_.kernelSizeMap();
      const auto& kernels = pass.blur_count == settings_.blur_passes ? kernels_ : medium_kernels_;
      const Texture2D* previous_sum =
          pass.blur_index == 0 ? nullptr : &stage_sum_[current.index].texture();
      blur_pass_->runSummed(
          light_map_[current.index], previous_sum, blur_output_[1 - current.index],
          kernels[static_cast<std::size_t>(pass.blur_index)], inputs, pass.dilate_texels, cull);
      current = {1 - current.index, true};
      break;
    }
    case PassKind::kFinal: {
      final_pass_->run(final_target_, all_draws_, lighting_,
                       finalInputs(current, settings_.diffuse_only));
      // Inside the pass (and its timing): read-back, display blits and dumps see the resolve.
      if (final_multisample_) final_multisample_.resolveInto(final_target_.framebuffer());
      break;
    }
  }
}

}  // namespace skin
