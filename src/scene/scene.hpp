// The scene as the renderer consumes it: CPU-side meshes, images, lights and camera.
// Everything here is plain data with no GL dependency, so loaders, the default-head
// generator and the CPU reference renderer all produce and read the same types.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace skin {

// An 8-bit image in memory, row 0 at the top (the way PNG/JPEG and glTF store it, and the
// way glTF UVs address it: v = 0 is the first row).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;  // 1..4
  std::vector<std::uint8_t> pixels;

  bool empty() const { return pixels.empty(); }
  std::uint8_t at(int x, int y, int c) const {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
};

// Triangle mesh, indexed. Positions in metres (glTF convention), normals unit length,
// tangents xyz + handedness sign in w (glTF convention).
struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec4> tangents;  // empty when the mesh has none and no normal map needs them
  std::vector<glm::vec2> uv0;       // material textures; also the light-map chart unless uv1 exists
  std::vector<glm::vec2> uv1;       // optional separate light-map unwrap
  std::vector<std::uint32_t> indices;

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return indices.size() / 3; }
  // The unwrap the texture-space passes rasterize at.
  const std::vector<glm::vec2>& lightMapUv() const { return uv1.empty() ? uv0 : uv1; }
};

// What a mesh is for: skin gets the texture-space passes; hair is a translucent shadow
// caster, alpha-blended in the final pass; opaque parts (eyes, teeth) are shaded plainly
// and still cast shadows.
enum class MeshRole { kSkin, kHair, kOpaque };

// Thin, translucent skin (ears, where the kernel-size map is near 2x): the kernel-size multiplier
// (red / 128) at or above which skin counts as thin. The cull pass never culls it (its blur
// support wraps round a rim a millimetre or two in radius) and the bench measures its
// scattering apart (light diffuses through it from the other side, which a blur over one
// surface cannot do).
inline constexpr float kThinSkinKernelMultiplier = 1.75f;

struct Material {
  std::string name;
  glm::vec4 base_color_factor{1.0f};
  std::optional<Image> base_color;  // sRGB-encoded
  std::optional<Image> normal_map;  // tangent space, linear
  float normal_scale = 1.0f;
  float roughness = 0.45f;
  float specular_intensity = 0.35f;      // F0-like scale of the specular lobe (skin is ~0.028)
  std::optional<Image> specular_map;     // optional: red channel scales the specular intensity
  std::optional<Image> kernel_size_map;  // 8-bit, red channel; see KernelSizeMap
  std::optional<Image> occlusion_map;    // linear, red channel (glTF occlusionTexture)
  float occlusion_strength = 1.0f;
  float alpha_cutoff = 0.5f;
};

// A mesh as scene objects hold it: one decoded copy shared by every object that instances it
// (a glTF node tree placing one mesh 10,000 times holds it once, on the CPU and in the GPU
// scene). Reading goes through `->`, `*` or the conversion to const Mesh&; edit() copies the
// mesh first when another object shares it, so editing one object never changes another.
class SharedMesh {
 public:
  SharedMesh() : mesh_(std::make_shared<Mesh>()) {}
  SharedMesh(Mesh mesh) : mesh_(std::make_shared<Mesh>(std::move(mesh))) {}  // NOLINT: implicit

  const Mesh& operator*() const { return *mesh_; }
  const Mesh* operator->() const { return mesh_.get(); }
  operator const Mesh&() const { return *mesh_; }  // NOLINT: implicit, read-only
  Mesh& edit() {
    if (mesh_.use_count() > 1) mesh_ = std::make_shared<Mesh>(*mesh_);
    return *mesh_;
  }
  bool sharesDataWith(const SharedMesh& other) const { return mesh_ == other.mesh_; }

 private:
  std::shared_ptr<Mesh> mesh_;  // never null
};

struct SceneObject {
  SharedMesh mesh;
  Material material;
  MeshRole role = MeshRole::kSkin;
  glm::mat4 model{1.0f};  // object → world
};

// Directional light: `direction` points from the surface towards the light (unit length).
struct DirectionalLight {
  glm::vec3 direction{0.0f, 0.0f, 1.0f};
  glm::vec3 color{1.0f};   // linear RGB
  float intensity = 1.0f;  // irradiance at normal incidence, in the renderer's linear units
  bool casts_shadow = false;
};

// Light from all around that no directional light accounts for: a sky above and a ground
// below, each of uniform radiance. Its irradiance is exactly linear in the cosine to `up`
// (a first-order spherical-harmonic environment), so shaders and the CPU reference evaluate
// the same closed form. Unshadowed: the shadow map holds only the directional key.
struct AmbientLight {
  glm::vec3 sky_irradiance{0.0f};     // on a surface facing `up`, linear RGB
  glm::vec3 ground_irradiance{0.0f};  // on a surface facing away from `up`
  glm::vec3 up{0.0f, 1.0f, 0.0f};     // unit length, world space

  bool isZero() const {
    return sky_irradiance == glm::vec3(0.0f) && ground_irradiance == glm::vec3(0.0f);
  }
  // Irradiance on a surface of unit normal `n`.
  glm::vec3 irradiance(const glm::vec3& n) const {
    const float sky_weight = 0.5f + 0.5f * glm::dot(n, up);
    return ground_irradiance + (sky_irradiance - ground_irradiance) * sky_weight;
  }
};

struct Camera {
  glm::vec3 position{0.0f, 0.0f, 0.6f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float vertical_fov_deg = 30.0f;
  float near_m = 0.05f;
  float far_m = 5.0f;
};

struct Scene {
  std::string name;
  std::vector<SceneObject> objects;
  std::vector<DirectionalLight> lights;
  AmbientLight ambient;  // zero unless the scene or the default rig brings one
  Camera camera;
  // False: `camera` is a placeholder and the renderer frames worldBounds() itself.
  bool camera_from_file = false;
};

// Axis-aligned bounds in world space over every object.
struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
  glm::vec3 center() const { return 0.5f * (min + max); }
  float radius() const { return 0.5f * glm::length(max - min); }
};
Bounds worldBounds(const Scene& scene);

}  // namespace skin
