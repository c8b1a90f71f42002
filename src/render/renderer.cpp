#include "render/renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

#include "base/image_io.hpp"
#include "gl/program.hpp"
#include "passes/cull_pass.hpp"
#include "passes/final_pass.hpp"
#include "passes/hair_shadow_pass.hpp"
#include "passes/irradiance_pass.hpp"
#include "passes/mesh_upload.hpp"
#include "passes/pass_support.hpp"
#include "passes/poisson_blur_pass.hpp"
#include "passes/preintegrated_lut.hpp"
#include "passes/shadow_pass.hpp"
#include "passes/stretch_map_pass.hpp"
#include "passes/texture_view_pass.hpp"

namespace skin {

struct Renderer::GpuObject {
  MeshBuffer mesh;
  Texture2D albedo;
  Texture2D normal_map;
  Texture2D specular_map;
  Texture2D kernel_size_map;
  MeshRole role = MeshRole::kSkin;
  glm::dmat4 model{1.0};
  MaterialTextures material;
};

namespace {

Texture2D uploadImage(const Image& image, bool srgb, const std::string& label) {
  // Expand to RGBA so every image uses one of the formats GLES 3.0 guarantees.
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(image.width) * image.height * 4);
  for (int i = 0; i < image.width * image.height; ++i) {
    for (int c = 0; c < 4; ++c) {
      std::uint8_t v = 255;
      if (image.channels == 1 || image.channels == 2) {
        v = c < 3 ? image.pixels[static_cast<std::size_t>(i) * image.channels]
                  : (image.channels == 2 ? image.pixels[static_cast<std::size_t>(i) * 2 + 1] : 255);
      } else if (c < image.channels) {
        v = image.pixels[static_cast<std::size_t>(i) * image.channels + c];
      }
      rgba[static_cast<std::size_t>(i) * 4 + c] = v;
    }
  }
  return Texture2D(image.width, image.height, srgb ? formats::kSrgba8 : formats::kRgba8,
                   rgba.data(), {GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, GL_REPEAT}, label, true);
}

Texture2D uploadKernelSizeMap(const Image& image, const std::string& label) {
  std::vector<std::uint8_t> red(static_cast<std::size_t>(image.width) * image.height);
  for (std::size_t i = 0; i < red.size(); ++i) red[i] = image.pixels[i * image.channels];
  return Texture2D(image.width, image.height, formats::kR8, red.data(),
                   {GL_LINEAR, GL_LINEAR, GL_CLAMP_TO_EDGE}, label);
}

glm::mat4 toFloat(const glm::dmat4& m) {
  return glm::mat4(m);
}

}  // namespace

Renderer::Renderer(const GlCapabilities& caps, const Scene& scene, const RenderSettings& settings)
    : caps_(caps), settings_(settings), scene_(scene), timer_(caps) {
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

  for (const SceneObject& object : scene.objects) {
    ++summary_.objects;
    if (object.role == MeshRole::kSkin) ++summary_.skin_objects;
    if (object.role == MeshRole::kHair) ++summary_.hair_objects;
  }
  // The head is the skin (hair cards and eyes do not move its centre); without skin, everything.
  Bounds skin_bounds;
  bool first = true;
  for (const SceneObject& object : scene.objects) {
    if (summary_.skin_objects > 0 && object.role != MeshRole::kSkin) continue;
    for (const glm::vec3& p : object.mesh.positions) {
      const glm::vec3 w = glm::vec3(object.model * glm::vec4(p, 1.0f));
      skin_bounds.min = first ? w : glm::min(skin_bounds.min, w);
      skin_bounds.max = first ? w : glm::max(skin_bounds.max, w);
      first = false;
    }
  }
  for (const auto& light : scene.lights) summary_.has_shadow_light |= light.casts_shadow;
  if (first) skin_bounds = Bounds{};
  head_center_ = glm::dvec3(skin_bounds.center());
  head_radius_ = std::max(static_cast<double>(skin_bounds.radius()), 1e-3);
  // Targets and passes for the most this scene and these settings can ask of a frame; the
  // per-frame plans (culling, LOD, reuse) only ever leave work out.
  plan_ = planResources(summary_, settings);
  const bool any_blur = plan_.has(PassKind::kBlur);

  for (const SceneObject& object : scene.objects) {
    auto gpu = std::make_unique<GpuObject>();
    gpu->mesh = uploadMesh(object.mesh);
    gpu->role = object.role;
    gpu->model = glm::dmat4(object.model);
    const Material& m = object.material;
    gpu->material.base_color = m.base_color_factor;
    gpu->material.roughness = m.roughness;
    gpu->material.specular_intensity = m.specular_intensity;
    gpu->material.normal_scale = m.normal_scale;
    if (m.base_color) {
      gpu->albedo = uploadImage(*m.base_color, true, object.mesh.name + " base colour");
      gpu->material.albedo = &gpu->albedo;
    }
    if (m.normal_map) {
      gpu->normal_map = uploadImage(*m.normal_map, false, object.mesh.name + " normal map");
      gpu->material.normal_map = &gpu->normal_map;
    }
    if (m.specular_map) {
      gpu->specular_map = uploadImage(*m.specular_map, false, object.mesh.name + " specular map");
      gpu->material.specular_map = &gpu->specular_map;
    }
    gpu->material.alpha_cutoff = 0.0f;  // glTF OPAQUE ignores alpha; hair blends instead
    if (m.kernel_size_map && object.role == MeshRole::kSkin &&
        plan_.technique == Technique::kTextureSpace) {
      gpu->kernel_size_map =
          uploadKernelSizeMap(*m.kernel_size_map, object.mesh.name + " kernel size");
      if (!kernel_size_map_) kernel_size_map_ = &gpu->kernel_size_map;
    }
    objects_.push_back(std::move(gpu));
  }

  final_pass_ = std::make_unique<FinalPass>();
  if (settings.technique == Technique::kPreintegrated) {
    // Built at start-up from the same six Gaussians the blur is fitted to.
    const PreintegratedLut lut = buildPreintegratedLut();
    const std::vector<std::uint8_t> texels = lut.toRgba8();
    preintegrated_lut_ = Texture2D(lut.width, lut.height, formats::kRgba8, texels.data(),
                                   {GL_LINEAR, GL_LINEAR, GL_CLAMP_TO_EDGE}, "pre-integrated LUT");
    lut_curvature_range_ = glm::vec2(static_cast<float>(lut.min_curvature_per_mm),
                                     static_cast<float>(lut.max_curvature_per_mm));
  }
  final_target_ = RenderTarget(settings.width, settings.height, formats::kRgba8,
                               DepthAttachment::kRenderbuffer24, "final image");
  if (plan_.shadow_map_size > 0) {
    shadow_pass_ = std::make_unique<ShadowPass>();
    shadow_map_ = DepthTarget(plan_.shadow_map_size, plan_.hair_shadow, "shadow map");
    if (plan_.hair_shadow) hair_shadow_pass_ = std::make_unique<HairShadowPass>();
  }
  if (plan_.light_map_size > 0) {
    const int size = plan_.light_map_size;
    irradiance_pass_ = std::make_unique<IrradiancePass>(light_map_format_ == &formats::kRgba16f);
    stretch_pass_ = std::make_unique<StretchMapPass>();
    for (int i = 0; i < 2; ++i) {
      light_map_[i] = RenderTarget(size, size, *light_map_format_, DepthAttachment::kNone,
                                   "light map " + std::to_string(i));
    }
    if (settings.cull) {
      cull_pass_ = std::make_unique<CullPass>();
      cull_mask_ = DepthBuffer(size, size, "light-map cull mask");
      for (auto& lm : light_map_) lm.attachSharedDepth(cull_mask_.name());
    }
    if (any_blur) {
      blur_pass_ = std::make_unique<PoissonBlurPass>(light_map_format_ == &formats::kRgba16f);
      kernels_ =
          fitBlurKernels(settings.blur_passes, settings.poisson_taps, settings.blur_radius_scale);
      const int medium = std::min(settings.blur_passes, settings.lod_medium_blur_passes);
      medium_kernels_ = fitBlurKernels(medium, settings.poisson_taps, settings.blur_radius_scale);
      stretch_map_ = RenderTarget(size, size, formats::kRgba8, DepthAttachment::kNone,
                                  "stretch map", {GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE});
      for (int i = 0; i < 2; ++i) {
        stage_sum_[i] = RenderTarget(size, size, *light_map_format_, DepthAttachment::kNone,
                                     "blur stage sum " + std::to_string(i));
        blur_output_[i] =
            MrtFramebuffer(light_map_[i].texture(), stage_sum_[i].texture(),
                           cull_mask_ ? cull_mask_.name() : 0, "blur output " + std::to_string(i));
      }
    }
  }
  prepareDraws();
  if (stretch_map_) {
    stretch_pass_->run(stretch_map_, skin_draws_);
    if (cull_pass_) markDilationRing();
  }
  // Skin triangles' UV areas and facing, for the per-frame texel-fraction estimate.
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& object = scene.objects[o];
    if (object.role != MeshRole::kSkin) continue;
    const Mesh& mesh = object.mesh;
    const auto& uv = mesh.lightMapUv();
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
      if (a >= uv.size() || b >= uv.size() || c >= uv.size()) continue;
      const glm::vec2 e1 = uv[b] - uv[a], e2 = uv[c] - uv[a];
      const double area =
          0.5 * std::abs(static_cast<double>(e1.x) * e2.y - static_cast<double>(e1.y) * e2.x);
      glm::vec3 n = mesh.normals.size() == mesh.positions.size()
                        ? mesh.normals[a] + mesh.normals[b] + mesh.normals[c]
                        : glm::cross(mesh.positions[b] - mesh.positions[a],
                                     mesh.positions[c] - mesh.positions[a]);
      uv_triangles_.push_back(
          {n, (mesh.positions[a] + mesh.positions[b] + mesh.positions[c]) / 3.0f, area, o});
      uv_area_total_ += area;
    }
  }
}

// The gutter texels the first blur pass dilates into (Chebyshev distance <= dilation_texels
// from a chart), as runs per row, for the cull pass to keep as static geometry.
void Renderer::markDilationRing() {
  const int size = stretch_map_.width();
  const std::vector<std::uint8_t> texels = stretch_map_.readRgba8();
  const int reach = settings_.dilation ? settings_.dilation_texels : 0;
  auto chart = [&](int u, int v) {
    return texels[(static_cast<std::size_t>(v) * size + u) * 4 + 3] >= 128;
  };
  std::vector<CullPass::RingSpan> spans;
  for (int y = 0; y < size && reach > 0; ++y) {
    int run_start = -1;
    for (int x = 0; x <= size; ++x) {
      bool ring = false;
      if (x < size && !chart(x, y)) {
        for (int dy = -reach; dy <= reach && !ring; ++dy) {
          for (int dx = -reach; dx <= reach && !ring; ++dx) {
            const int u = x + dx, v = y + dy;
            ring = u >= 0 && v >= 0 && u < size && v < size && chart(u, v);
          }
        }
      }
      if (ring && run_start < 0) run_start = x;
      if (!ring && run_start >= 0) {
        spans.push_back({y, run_start, x - 1});
        run_start = -1;
      }
    }
  }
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

void Renderer::prepareDraws() {
  const glm::dmat4 world_to_head = glm::translate(glm::dmat4(1.0), -head_center_);
  // Lights: the first shadow caster owns the shadow map.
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
  all_draws_.clear();
  skin_draws_.clear();
  hair_draws_.clear();
  skin_objects_.clear();
  for (std::size_t index = 0; index < objects_.size(); ++index) {
    const auto& object = objects_[index];
    MeshDraw draw;
    draw.mesh = &object->mesh;
    const glm::dmat4 object_to_head = world_to_head * object->model;
    draw.object_to_head = toFloat(object_to_head);
    draw.normal_matrix = glm::mat3(glm::transpose(glm::inverse(glm::dmat3(object->model))));
    draw.object_to_clip = toFloat(projection * view * object_to_head);
    draw.object_to_shadow = toFloat(shadow.head_to_shadow * object_to_head);
    draw.object_to_light_clip = toFloat(shadow.head_to_light_clip * object_to_head);
    // ~1.5 shadow texels along the normal, in object units (undo the model's scale).
    const double model_scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(object->model))));
    draw.shadow_normal_offset =
        static_cast<float>(1.5 * shadow.texel_m / std::max(model_scale, 1e-12));
    draw.material = object->material;
    draw.role = object->role;
    draw.use_light_map = object->role == MeshRole::kSkin && plan_.light_map_size > 0;
    all_draws_.push_back(draw);
    if (object->role == MeshRole::kSkin) {
      skin_draws_.push_back(draw);
      skin_objects_.push_back(index);
    }
    if (object->role == MeshRole::kHair) hair_draws_.push_back(draw);
  }
}

FrameView Renderer::viewForThisFrame(double* equivalent_distance) {
  FrameView view;
  // Frustum test of the head's bounding sphere (centre at the origin of the head frame)
  // against the six planes of the camera's clip volume (Gribb & Hartmann).
  const glm::dmat4& m = head_view_projection_;
  const glm::dvec4 row0(m[0][0], m[1][0], m[2][0], m[3][0]);
  const glm::dvec4 row1(m[0][1], m[1][1], m[2][1], m[3][1]);
  const glm::dvec4 row2(m[0][2], m[1][2], m[2][2], m[3][2]);
  const glm::dvec4 row3(m[0][3], m[1][3], m[2][3], m[3][3]);
  for (const glm::dvec4& plane :
       {row3 + row0, row3 - row0, row3 + row1, row3 - row1, row3 + row2, row3 - row2}) {
    const double length = glm::length(glm::dvec3(plane));
    if (length > 0.0 && plane.w / length < -head_radius_) view.head_in_frustum = false;
  }
  const double distance = glm::length(glm::dvec3(camera_position_head_));
  *equivalent_distance = equivalentDistance(distance, head_radius_,
                                            static_cast<double>(scene_.camera.vertical_fov_deg));
  view.lod = selectLod(lod_, *equivalent_distance, settings_);
  view.light_map_valid = light_map_valid_ && light_map_complete_;
  view.refresh_forced = refresh_forced_;
  return view;
}

void Renderer::updateFacingTriangles() {
  // Vertex facing with slack past the per-texel margin: a texel's normal and view vector are
  // interpolations of its triangle's, so a triangle whose three vertices all face away by
  // more than margin + slack holds no texel the cull mask keeps.
  constexpr float kSlack = 0.1f;
  const float keep_above = -settings_.cull_margin - kSlack;
  facing_triangles_.resize(skin_draws_.size());
  std::vector<std::uint32_t>& indices = facing_scratch_indices_;
  std::vector<char>& facing = facing_scratch_vertices_;
  for (std::size_t d = 0; d < skin_draws_.size(); ++d) {
    MeshDraw& draw = skin_draws_[d];
    const Mesh& mesh = scene_.objects[skin_objects_[d]].mesh;
    const std::size_t n = mesh.positions.size();
    facing.assign(n, 1);
    for (std::size_t v = 0; v < n; ++v) {
      // Missing normals are (0, 0, 1), as MeshBuffer uploads them.
      const glm::vec3 normal = v < mesh.normals.size() ? mesh.normals[v] : glm::vec3(0, 0, 1);
      const glm::vec3 nn = glm::normalize(draw.normal_matrix * normal);
      const glm::vec3 p = glm::vec3(draw.object_to_head * glm::vec4(mesh.positions[v], 1.0f));
      const float cosine = glm::dot(nn, glm::normalize(camera_position_head_ - p));
      facing[v] = !(cosine <= keep_above);  // NaN stays in: the texels decide
    }
    indices.clear();
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
      if (a >= n || b >= n || c >= n) continue;  // never index past the mesh
      if (facing[a] || facing[b] || facing[c]) indices.insert(indices.end(), {a, b, c});
    }
    facing_triangles_[d].upload(indices);
    draw.facing_triangles = &facing_triangles_[d];
  }
}

double Renderer::estimateTexelFraction() const {
  if (uv_area_total_ <= 0.0) return 0.0;
  const float margin = settings_.cull_margin;
  double kept = 0.0;
  for (const UvTriangle& t : uv_triangles_) {
    const MeshDraw& draw = all_draws_[t.object];
    const glm::vec3 n = glm::normalize(draw.normal_matrix * t.normal_object);
    const glm::vec3 p = glm::vec3(draw.object_to_head * glm::vec4(t.centroid_object, 1.0f));
    const glm::vec3 v = glm::normalize(camera_position_head_ - p);
    if (glm::dot(n, v) > -margin) kept += t.uv_area;
  }
  return kept / uv_area_total_;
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
  const bool refresh = plan_.has(PassKind::kIrradiance);
  // A refresh that leads into reuse must be complete: far frames may later be seen from any
  // side, so the first far frame refreshes without culling.
  const bool cull = cull_pass_ && refresh && plan_.lod != LodLevel::kFar;
  const bool clear_mask_only = cull_pass_ && plan_.frustum_culled;
  if (!refresh) {
    stats.texel_fraction = 0.0;
  } else {
    stats.texel_fraction = cull ? estimateTexelFraction() : 1.0;
  }
  if (cull) updateFacingTriangles();

  int current = final_light_map_;
  bool current_is_sum = final_is_stage_sum_;
  for (const PlannedPass& pass : plan_.passes) {
    if (pass.kind == PassKind::kCull && !cull && !clear_mask_only) continue;
    timer_.begin(passName(pass.kind));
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
        current = 0;
        current_is_sum = false;
        break;
      case PassKind::kBlur: {
        BlurInputs inputs;
        inputs.stretch_map = &stretch_map_.texture();
        inputs.kernel_size_map = kernel_size_map_;
        const auto& kernels = pass.blur_count == settings_.blur_passes ? kernels_ : medium_kernels_;
        const Texture2D* previous_sum =
            pass.blur_index == 0 ? nullptr : &stage_sum_[current].texture();
        blur_pass_->runSummed(light_map_[current], previous_sum, blur_output_[1 - current],
                              kernels[static_cast<std::size_t>(pass.blur_index)], inputs,
                              pass.dilate_texels, cull);
        current = 1 - current;
        current_is_sum = true;
        break;
      }
      case PassKind::kFinal: {
        FinalInputs inputs;
        if (plan_.light_map_size > 0) {
          inputs.light_map =
              current_is_sum ? &stage_sum_[current].texture() : &light_map_[current].texture();
          inputs.light_map_decode = 1.0f / encode_scale_;
        }
        inputs.camera_position_head = camera_position_head_;
        if (preintegrated_lut_) {
          inputs.preintegrated_lut = &preintegrated_lut_;
          inputs.lut_curvature_range_per_mm = lut_curvature_range_;
        }
        final_pass_->run(final_target_, all_draws_, lighting_, inputs);
        break;
      }
    }
    timer_.end();
    if (stages) {
      switch (pass.kind) {
        case PassKind::kShadow: {
          RenderTarget view_target(shadow_map_.size(), shadow_map_.size(), formats::kRgba8,
                                   DepthAttachment::kNone, "shadow map view");
          if (!view_pass_) view_pass_ = std::make_unique<TextureViewPass>();
          view_pass_->run(shadow_map_.texture(), view_target, true, true);
          dumpStage(*stages, "shadow_map.png", view_target, false);
          break;
        }
        case PassKind::kHairShadow: {
          RenderTarget view_target(shadow_map_.size(), shadow_map_.size(), formats::kRgba8,
                                   DepthAttachment::kNone, "hair opacity view");
          if (!view_pass_) view_pass_ = std::make_unique<TextureViewPass>();
          view_pass_->run(shadow_map_.hairOpacity(), view_target, false, false);
          dumpStage(*stages, "hair_shadow.png", view_target, false);
          break;
        }
        case PassKind::kCull:
          break;
        case PassKind::kIrradiance:
          dumpStage(*stages, "lightmap_0_irradiance.png", light_map_[0], true);
          if (stretch_map_) dumpStage(*stages, "stretch_map.png", stretch_map_, false);
          break;
        case PassKind::kBlur:
          dumpStage(*stages, "lightmap_" + std::to_string(pass.blur_index + 1) + "_blur.png",
                    light_map_[current], true);
          if (pass.blur_index + 1 == pass.blur_count) {
            dumpStage(*stages, "lightmap_combined.png", stage_sum_[current], true);
          }
          break;
        case PassKind::kFinal:
          stages->stage("final.png", final_target_.width(), final_target_.height(),
                        finalImageRgba8());
          break;
      }
    }
  }
  if (refresh) {
    light_map_valid_ = true;
    light_map_complete_ = !cull;
    refresh_forced_ = false;
  }
  final_light_map_ = current;
  final_is_stage_sum_ = current_is_sum;
  stats.passes = timer_.collect();
  for (const auto& p : stats.passes) stats.gpu_ms += p.ms;
  glFinish();
  stats.cpu_ms = nowMs() - start;
  return stats;
}

double Renderer::cullMaskCoverage() const {
  if (!cull_mask_ || !stretch_map_) return 1.0;
  // Draw white wherever the mask lets a pass through, into a target that shares the mask.
  RenderTarget probe(light_map_[0].width(), light_map_[0].height(), formats::kRgba8,
                     DepthAttachment::kNone, "cull mask probe");
  probe.attachSharedDepth(cull_mask_.name());
  probe.bindForDrawing();
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  Program white("fullscreen.vert", "cull_mask_view.frag");
  VertexArrayName empty = genVertexArray();
  useCullMask(true);
  white.use();
  glBindVertexArray(empty.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  useCullMask(false);
  const auto mask = probe.readRgba8();
  const auto charts = stretch_map_.readRgba8();
  std::size_t covered = 0, kept = 0;
  for (std::size_t i = 0; i < mask.size(); i += 4) {
    if (charts[i + 3] < 128) continue;
    ++covered;
    if (mask[i] > 128) ++kept;
  }
  return covered ? static_cast<double>(kept) / covered : 0.0;
}

void Renderer::dumpStage(StageSink& stages, const std::string& name, const RenderTarget& target,
                         bool light_map) const {
  std::vector<std::uint8_t> pixels;
  if (light_map) {
    pixels = linearToDisplayRgba8(target.readRgbaFloat(), 1.0f / encode_scale_);
  } else {
    pixels = target.readRgba8();
  }
  // Texture rows start at v = 0, which is the top of an image in glTF's convention.
  stages.stage(name, target.width(), target.height(), pixels);
}

std::vector<std::uint8_t> Renderer::finalImageRgba8() const {
  return flipRows(final_target_.readRgba8(), final_target_.width(), final_target_.height(), 4);
}

void Renderer::blitFinalImage(GLuint draw_framebuffer, int width, int height) const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, final_target_.framebuffer());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, draw_framebuffer);
  const int w = final_target_.width(), h = final_target_.height();
  // Both are bottom-up GL images: no flip.
  glBlitFramebuffer(0, 0, w, h, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                    w == width && h == height ? GL_NEAREST : GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_framebuffer);
  checkGl("blit of the final image to framebuffer " + std::to_string(draw_framebuffer));
}

std::vector<float> Renderer::lightMapLinear() const {
  if (plan_.light_map_size == 0) return {};
  std::vector<float> values = finalLightMap().readRgbaFloat();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i % 4 != 3) values[i] /= encode_scale_;
  }
  return values;
}

std::size_t Renderer::renderTargetBytes() const {
  std::size_t total = final_target_.bytes();
  if (shadow_map_) total += shadow_map_.bytes();
  if (cull_mask_) total += cull_mask_.bytes();
  for (const auto& lm : light_map_) {
    if (lm) total += lm.bytes();
  }
  for (const auto& sum : stage_sum_) {
    if (sum) total += sum.bytes();
  }
  if (stretch_map_) total += stretch_map_.bytes();
  return total;
}

}  // namespace skin
