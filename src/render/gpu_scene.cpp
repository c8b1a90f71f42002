#include "render/gpu_scene.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "passes/mesh_upload.hpp"

namespace skin {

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

std::unique_ptr<GpuObject> uploadObject(const SceneObject& object,
                                        std::shared_ptr<const MeshBuffer> mesh,
                                        bool kernel_size_map) {
  auto gpu = std::make_unique<GpuObject>();
  gpu->mesh = std::move(mesh);
  gpu->role = object.role;
  gpu->model = glm::dmat4(object.model);
  const Material& m = object.material;
  gpu->material.base_color = m.base_color_factor;
  gpu->material.roughness = m.roughness;
  gpu->material.specular_intensity = m.specular_intensity;
  gpu->material.normal_scale = m.normal_scale;
  if (m.base_color) {
    gpu->albedo = uploadImage(*m.base_color, true, object.mesh->name + " base colour");
    gpu->material.albedo = &gpu->albedo;
  }
  if (m.normal_map) {
    gpu->normal_map = uploadImage(*m.normal_map, false, object.mesh->name + " normal map");
    gpu->material.normal_map = &gpu->normal_map;
  }
  if (m.specular_map) {
    gpu->specular_map = uploadImage(*m.specular_map, false, object.mesh->name + " specular map");
    gpu->material.specular_map = &gpu->specular_map;
  }
  if (m.occlusion_map) {
    gpu->occlusion_map = uploadImage(*m.occlusion_map, false, object.mesh->name + " occlusion");
    gpu->material.occlusion_map = &gpu->occlusion_map;
  }
  gpu->material.occlusion_strength = m.occlusion_strength;
  gpu->material.alpha_cutoff = 0.0f;  // glTF OPAQUE ignores alpha; hair blends instead
  if (kernel_size_map && m.kernel_size_map && object.role == MeshRole::kSkin &&
      hasLightMapUnwrap(object)) {
    gpu->kernel_size_map =
        uploadKernelSizeMap(*m.kernel_size_map, object.mesh->name + " kernel size");
  }
  return gpu;
}

}  // namespace

GpuScene::GpuScene(const Scene& scene, bool kernel_size_maps) {
  // One buffer per distinct mesh: the instances of one (a glTF node tree) draw the same buffer.
  std::map<const Mesh*, std::shared_ptr<const MeshBuffer>> buffers;
  for (const SceneObject& object : scene.objects) {
    std::shared_ptr<const MeshBuffer>& mesh = buffers[&*object.mesh];
    if (!mesh) mesh = std::make_shared<const MeshBuffer>(uploadMesh(object.mesh));
    objects_.push_back(uploadObject(object, mesh, kernel_size_maps));
    if (!kernel_size_map_ && objects_.back()->kernel_size_map) {
      kernel_size_map_ = &objects_.back()->kernel_size_map;
    }
  }
}

MeshDraw GpuScene::draw(std::size_t index, const DrawTransforms& transforms,
                        bool use_light_map) const {
  const GpuObject& object = *objects_[index];
  const glm::dmat4 object_to_head = transforms.world_to_head * object.model;
  MeshDraw draw;
  draw.mesh = object.mesh.get();
  draw.object_to_head = glm::mat4(object_to_head);
  draw.normal_matrix = glm::mat3(glm::transpose(glm::inverse(glm::dmat3(object.model))));
  draw.object_to_clip = glm::mat4(transforms.head_to_clip * object_to_head);
  draw.object_to_shadow = glm::mat4(transforms.shadow.head_to_shadow * object_to_head);
  draw.object_to_light_clip = glm::mat4(transforms.shadow.head_to_light_clip * object_to_head);
  // kShadowNormalOffsetTexels along the normal, in object units (undo the model's scale).
  const double model_scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(object.model))));
  draw.shadow_normal_offset = static_cast<float>(
      kShadowNormalOffsetTexels * transforms.shadow.texel_m / std::max(model_scale, 1e-12));
  draw.material = object.material;
  draw.role = object.role;
  draw.use_light_map = use_light_map && object.role == MeshRole::kSkin;
  return draw;
}

}  // namespace skin
