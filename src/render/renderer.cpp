#include "render/renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

#include "passes/final_pass.hpp"
#include "passes/irradiance_pass.hpp"
#include "passes/poisson_blur_pass.hpp"
#include "passes/shadow_pass.hpp"
#include "passes/stretch_map_pass.hpp"
#include "passes/texture_view_pass.hpp"
#include "render/image_io.hpp"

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

  SceneSummary summary;
  Bounds skin_bounds;
  bool first = true;
  for (const SceneObject& object : scene.objects) {
    ++summary.objects;
    if (object.role == MeshRole::kSkin) ++summary.skin_objects;
    for (const glm::vec3& p : object.mesh.positions) {
      const glm::vec3 w = glm::vec3(object.model * glm::vec4(p, 1.0f));
      skin_bounds.min = first ? w : glm::min(skin_bounds.min, w);
      skin_bounds.max = first ? w : glm::max(skin_bounds.max, w);
      first = false;
    }
  }
  for (const auto& light : scene.lights) summary.has_shadow_light |= light.casts_shadow;
  head_center_ = glm::dvec3(skin_bounds.center());
  head_radius_ = std::max(static_cast<double>(skin_bounds.radius()), 1e-3);
  plan_ = planFrame(summary, settings);

  for (const SceneObject& object : scene.objects) {
    auto gpu = std::make_unique<GpuObject>();
    gpu->mesh = MeshBuffer(object.mesh);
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
    if (m.kernel_size_map && object.role == MeshRole::kSkin &&
        plan_.technique == Technique::kTextureSpace) {
      gpu->kernel_size_map =
          uploadKernelSizeMap(*m.kernel_size_map, object.mesh.name + " kernel size");
      if (!kernel_size_map_) kernel_size_map_ = &gpu->kernel_size_map;
    }
    objects_.push_back(std::move(gpu));
  }

  final_pass_ = std::make_unique<FinalPass>(settings.technique);
  final_target_ = RenderTarget(settings.width, settings.height, formats::kRgba8,
                               DepthAttachment::kRenderbuffer24, "final image");
  if (plan_.shadow_map_size > 0) {
    shadow_pass_ = std::make_unique<ShadowPass>();
    shadow_map_ = DepthTarget(plan_.shadow_map_size, "shadow map");
  }
  if (plan_.light_map_size > 0) {
    const int size = plan_.light_map_size;
    irradiance_pass_ = std::make_unique<IrradiancePass>();
    stretch_pass_ = std::make_unique<StretchMapPass>();
    for (int i = 0; i < 2; ++i) {
      light_map_[i] = RenderTarget(size, size, *light_map_format_, DepthAttachment::kNone,
                                   "light map " + std::to_string(i));
    }
    if (plan_.count(PassKind::kBlur) > 0) {
      blur_pass_ = std::make_unique<PoissonBlurPass>(light_map_format_ == &formats::kRgba16f);
      kernels_ =
          fitBlurKernels(settings.blur_passes, settings.poisson_taps, settings.blur_radius_scale);
      stretch_map_ = RenderTarget(size, size, formats::kRgba8, DepthAttachment::kNone,
                                  "stretch map", {GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE});
    }
  }
  prepareDraws();
  if (stretch_map_) stretch_pass_->run(stretch_map_, skin_draws_);
}

Renderer::~Renderer() = default;

void Renderer::setLights(const std::vector<DirectionalLight>& lights) {
  scene_.lights = lights;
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
  if (lighting_.shadow_light >= 0) lighting_.shadow_map = &shadow_map_;

  const Camera& camera = scene_.camera;
  const glm::dvec3 eye = glm::dvec3(camera.position) - head_center_;
  const glm::dvec3 target = glm::dvec3(camera.target) - head_center_;
  camera_position_head_ = glm::vec3(eye);
  const glm::dmat4 view = glm::lookAt(eye, target, glm::dvec3(camera.up));
  const double aspect = static_cast<double>(settings_.width) / settings_.height;
  const glm::dmat4 projection =
      glm::perspective(glm::radians(static_cast<double>(camera.vertical_fov_deg)), aspect,
                       static_cast<double>(camera.near_m), static_cast<double>(camera.far_m));
  all_draws_.clear();
  skin_draws_.clear();
  for (const auto& object : objects_) {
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
    all_draws_.push_back(draw);
    if (object->role == MeshRole::kSkin) skin_draws_.push_back(draw);
  }
}

FrameStats Renderer::renderFrame(const std::string& dump_dir) {
  const double start = nowMs();
  FrameStats stats;
  stats.frame = frame_++;
  int current = 0;
  for (const PlannedPass& pass : plan_.passes) {
    timer_.begin(passName(pass.kind));
    switch (pass.kind) {
      case PassKind::kShadow:
        shadow_pass_->run(shadow_map_, all_draws_);
        break;
      case PassKind::kIrradiance:
        irradiance_pass_->run(light_map_[0], skin_draws_, lighting_, encode_scale_);
        current = 0;
        break;
      case PassKind::kBlur: {
        BlurInputs inputs;
        inputs.stretch_map = &stretch_map_.texture();
        inputs.kernel_size_map = kernel_size_map_;
        blur_pass_->run(light_map_[current], light_map_[1 - current],
                        kernels_[static_cast<std::size_t>(pass.blur_index)], inputs,
                        pass.dilate_texels);
        current = 1 - current;
        break;
      }
      case PassKind::kFinal: {
        FinalInputs inputs;
        if (plan_.light_map_size > 0) {
          inputs.light_map = &light_map_[current].texture();
          inputs.light_map_decode = 1.0f / encode_scale_;
        }
        inputs.camera_position_head = camera_position_head_;
        final_pass_->run(final_target_, all_draws_, lighting_, inputs);
        break;
      }
    }
    timer_.end();
    if (!dump_dir.empty()) {
      switch (pass.kind) {
        case PassKind::kShadow: {
          RenderTarget view(shadow_map_.size(), shadow_map_.size(), formats::kRgba8,
                            DepthAttachment::kNone, "shadow map view");
          if (!view_pass_) view_pass_ = std::make_unique<TextureViewPass>();
          view_pass_->run(shadow_map_.texture(), view, true, true);
          dumpStage(dump_dir, "shadow_map.png", view, false);
          break;
        }
        case PassKind::kIrradiance:
          dumpStage(dump_dir, "lightmap_0_irradiance.png", light_map_[0], true);
          if (stretch_map_) dumpStage(dump_dir, "stretch_map.png", stretch_map_, false);
          break;
        case PassKind::kBlur:
          dumpStage(dump_dir, "lightmap_" + std::to_string(pass.blur_index + 1) + "_blur.png",
                    light_map_[current], true);
          break;
        case PassKind::kFinal:
          writePng(dump_dir + "/final.png", final_target_.width(), final_target_.height(), 4,
                   finalImageRgba8());
          break;
      }
    }
  }
  final_light_map_ = current;
  stats.passes = timer_.collect();
  for (const auto& p : stats.passes) stats.gpu_ms += p.ms;
  glFinish();
  stats.cpu_ms = nowMs() - start;
  return stats;
}

void Renderer::dumpStage(const std::string& dir, const std::string& name,
                         const RenderTarget& target, bool light_map) const {
  std::vector<std::uint8_t> pixels;
  if (light_map) {
    pixels = linearToDisplayRgba8(target.readRgbaFloat(), 1.0f / encode_scale_);
  } else {
    pixels = target.readRgba8();
  }
  // Texture rows start at v = 0, which is the top of an image in glTF's convention.
  writePng(dir + "/" + name, target.width(), target.height(), 4, pixels);
}

std::vector<std::uint8_t> Renderer::finalImageRgba8() const {
  return flipRows(final_target_.readRgba8(), final_target_.width(), final_target_.height(), 4);
}

std::vector<float> Renderer::lightMapLinear() const {
  if (plan_.light_map_size == 0) return {};
  std::vector<float> values = light_map_[final_light_map_].readRgbaFloat();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i % 4 != 3) values[i] /= encode_scale_;
  }
  return values;
}

std::size_t Renderer::renderTargetBytes() const {
  std::size_t total = final_target_.bytes();
  if (shadow_map_) total += shadow_map_.bytes();
  for (const auto& lm : light_map_) {
    if (lm) total += lm.bytes();
  }
  if (stretch_map_) total += stretch_map_.bytes();
  return total;
}

}  // namespace skin
