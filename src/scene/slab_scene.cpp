#include "scene/slab_scene.hpp"

#include <cmath>
#include <cstdint>

namespace skin {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The slab's square inside the light map: 1/32 of gutter on every side (32 texels at 1024²,
// 8 at 256), wider than the first blur pass's 4-texel dilation at any map size.
constexpr double kUvInset = 1.0 / 32.0;
constexpr double kCameraDistanceM = 0.25;
constexpr double kCameraHalfHeightM = 0.018;  // seen at the slab, vertically
// The box reaches this far past the slab on every side it shadows, so the shadow covers the
// slab's whole dark half and the edge is straight across the whole slab.
constexpr double kOccluderMarginMm = 20.0;

glm::vec3 lightDirection(const SlabSceneOptions& options) {
  const double tilt = options.light_tilt_deg * kPi / 180.0;
  return glm::vec3(static_cast<float>(-std::sin(tilt)), 0.0f, static_cast<float>(std::cos(tilt)));
}

// The box's +X face and its top, in metres as stored (floats): the edge follows from these.
struct OccluderBox {
  glm::vec3 min;
  glm::vec3 max;
};
OccluderBox occluderBox(const SlabSceneOptions& options) {
  const glm::vec3 light = lightDirection(options);
  const double tan_tilt = -static_cast<double>(light.x) / light.z;
  const double top_mm = options.occluder_height_mm + options.occluder_thickness_mm;
  const double half = 0.5 * options.size_mm;
  // The top +X edge projects along the light onto x = 0: x_e + top · tan = 0.
  const double edge_mm = -top_mm * tan_tilt;
  OccluderBox box;
  box.max = glm::vec3(static_cast<float>(edge_mm * 1e-3),
                      static_cast<float>((half + kOccluderMarginMm) * 1e-3),
                      static_cast<float>(top_mm * 1e-3));
  box.min = glm::vec3(static_cast<float>((edge_mm - half - kOccluderMarginMm) * 1e-3), -box.max.y,
                      static_cast<float>(options.occluder_height_mm * 1e-3));
  return box;
}

SceneObject makeSlab(const SlabSceneOptions& options) {
  SceneObject object;
  object.role = MeshRole::kSkin;
  object.material.name = "slab-skin";
  object.material.base_color_factor = glm::vec4(options.albedo, options.albedo, options.albedo, 1);
  object.material.specular_intensity = options.specular_intensity;
  Mesh& mesh = object.mesh.edit();
  mesh.name = "slab";
  const int n = options.grid;
  const double size_m = options.size_mm * 1e-3;
  const double uv_span = 1.0 - 2.0 * kUvInset;
  for (int j = 0; j <= n; ++j) {
    const double t = static_cast<double>(j) / n;  // 0 at y = −size/2
    for (int i = 0; i <= n; ++i) {
      const double s = static_cast<double>(i) / n;  // 0 at x = −size/2
      mesh.positions.emplace_back(static_cast<float>((s - 0.5) * size_m),
                                  static_cast<float>((t - 0.5) * size_m), 0.0f);
      mesh.normals.emplace_back(0.0f, 0.0f, 1.0f);
      // Bitangent cross(N, T) · w = +Y, towards smaller v: image up, as glTF's normal maps read.
      mesh.tangents.emplace_back(1.0f, 0.0f, 0.0f, 1.0f);
      mesh.uv0.emplace_back(static_cast<float>(kUvInset + uv_span * s),
                            static_cast<float>(kUvInset + uv_span * (1.0 - t)));
    }
  }
  const auto vertex = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      // Counter-clockwise seen from +Z.
      mesh.indices.insert(mesh.indices.end(),
                          {vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j),
                           vertex(i + 1, j + 1), vertex(i, j + 1)});
    }
  }
  return object;
}

SceneObject makeOccluder(const SlabSceneOptions& options) {
  SceneObject object;
  object.role = MeshRole::kOpaque;
  object.material.name = "slab-occluder";
  object.material.base_color_factor = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
  Mesh& mesh = object.mesh.edit();
  mesh.name = "slab-occluder";
  const OccluderBox box = occluderBox(options);
  // One quad per face with its own normal, corners counter-clockwise seen from outside.
  const auto face = [&](const glm::vec3& normal, const glm::vec3& a, const glm::vec3& b,
                        const glm::vec3& c, const glm::vec3& d) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (const glm::vec3& p : {a, b, c, d}) {
      mesh.positions.push_back(p);
      mesh.normals.push_back(normal);
      mesh.uv0.emplace_back(0.0f, 0.0f);
    }
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  };
  const glm::vec3 lo = box.min, hi = box.max;
  const auto corner = [&](int x, int y, int z) {
    return glm::vec3(x ? hi.x : lo.x, y ? hi.y : lo.y, z ? hi.z : lo.z);
  };
  face({1, 0, 0}, corner(1, 0, 0), corner(1, 1, 0), corner(1, 1, 1), corner(1, 0, 1));
  face({-1, 0, 0}, corner(0, 0, 0), corner(0, 0, 1), corner(0, 1, 1), corner(0, 1, 0));
  face({0, 1, 0}, corner(0, 1, 0), corner(0, 1, 1), corner(1, 1, 1), corner(1, 1, 0));
  face({0, -1, 0}, corner(0, 0, 0), corner(1, 0, 0), corner(1, 0, 1), corner(0, 0, 1));
  face({0, 0, 1}, corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1));
  face({0, 0, -1}, corner(0, 0, 0), corner(0, 1, 0), corner(1, 1, 0), corner(1, 0, 0));
  return object;
}

}  // namespace

Scene makeSlabScene(const SlabSceneOptions& options) {
  Scene scene;
  scene.name = "slab";
  scene.objects.push_back(makeSlab(options));
  scene.objects.push_back(makeOccluder(options));

  DirectionalLight light;
  light.direction = lightDirection(options);
  light.color = glm::vec3(1.0f);
  // Irradiance 1 on the lit side: intensity · N·L = 1.
  light.intensity = 1.0f / light.direction.z;
  light.casts_shadow = true;
  scene.lights = {light};
  scene.ambient = AmbientLight{};  // none: the step goes from 0 to the full light

  scene.camera.position = {0.0f, 0.0f, static_cast<float>(kCameraDistanceM)};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.up = {0.0f, 1.0f, 0.0f};
  scene.camera.vertical_fov_deg =
      static_cast<float>(2.0 * std::atan(kCameraHalfHeightM / kCameraDistanceM) * 180.0 / kPi);
  scene.camera.near_m = 0.05f;
  scene.camera.far_m = 1.0f;
  scene.camera_from_file = true;  // framed for the edge, not around the bounds
  return scene;
}

SlabEdgeGeometry slabEdgeGeometry(const SlabSceneOptions& options) {
  const glm::dvec3 light(lightDirection(options));
  const OccluderBox box = occluderBox(options);
  SlabEdgeGeometry geometry;
  geometry.centre_m = glm::dvec3(0.0);
  geometry.normal = glm::dvec3(0.0, 0.0, 1.0);
  geometry.across = glm::dvec3(1.0, 0.0, 0.0);
  geometry.along = glm::dvec3(0.0, 1.0, 0.0);
  geometry.size_mm = options.size_mm;
  // The ray from the slab towards the light clears the box's top +X edge exactly here.
  geometry.edge_x_mm =
      (static_cast<double>(box.max.x) - static_cast<double>(box.max.z) * light.x / light.z) * 1e3;
  geometry.uv_min = glm::dvec2(kUvInset);
  geometry.uv_max = glm::dvec2(1.0 - kUvInset);
  const float intensity = 1.0f / lightDirection(options).z;
  geometry.lit_irradiance = static_cast<double>(intensity) * glm::normalize(light).z;
  return geometry;
}

double slabAcrossEdgeMm(const SlabEdgeGeometry& geometry, const glm::dvec3& world_m) {
  return glm::dot(world_m - geometry.centre_m, geometry.across) * 1e3 - geometry.edge_x_mm;
}

double slabAcrossEdgeMmFromUv(const SlabEdgeGeometry& geometry, const glm::dvec2& uv0) {
  const double s = (uv0.x - geometry.uv_min.x) / (geometry.uv_max.x - geometry.uv_min.x);
  return (s - 0.5) * geometry.size_mm - geometry.edge_x_mm;
}

}  // namespace skin
