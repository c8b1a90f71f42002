// The scene as the reference renderer traces it: every object's triangles in world space in
// double precision, opaque ones under one BVH and hair (translucent, alpha-textured cards or
// strands) under another, with what a hit needs for shading (interpolated normal, uv0, the
// object's material) and irradiance with ray-cast shadows: opaque casters block, hair
// transmits 1 - alpha * (1 - colour) per channel per layer, as light through a strand does.
//
// Shadow rays from an opaque surface start outside it: at the point offset along its flat
// triangle's geometric normal (the counter-clockwise side, outward on a closed body), and they
// ignore the triangle they start from and every back face (a triangle whose geometric normal
// points along the ray: the ray is leaving a closed body through it). Where the smooth
// (interpolated) normal faces the light but the flat triangle does not, such a ray passes
// through its own triangle into the body and out again, and is lit, as the smooth surface the
// normals describe is. (Starting on the light's side of the triangle instead puts the origin
// inside the body there, and the body's far side shadows it: a faceted band along the
// terminator.) Near an edge such a ray may enter through the neighbouring triangle instead
// (the origin's offset moves the crossing sideways by offset / tan of the grazing angle), so
// what is ignored is the ray's entry: its first front face, its own triangle or that
// neighbour. The price: an open, one-sided surface casts shadows only towards its front (seen
// from behind it is a back face); the GPU's shadow map draws both faces. Closed meshes, as the
// default head's, cast the same either way. Hair is a separate hierarchy, both faces, as
// before. With a ShadowVisibilityMap, its light's visibility is the GPU's shadow map evaluated
// at the point (plus the map's normal offset) instead, and every other light is unshadowed.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "reference/bvh.hpp"
#include "reference/shadow_visibility.hpp"
#include "scene/scene.hpp"

namespace skin {

struct SurfaceHit {
  std::uint32_t object = 0;
  std::uint32_t triangle = 0;  // within the object's mesh
  double u = 0.0, v = 0.0;     // barycentric weights of the triangle's 2nd and 3rd vertex
  double t = 0.0;
  glm::dvec3 position{0.0};
  glm::dvec3 geometric_normal{0.0};  // unit, counter-clockwise side
};

struct SurfaceIrradiance {
  glm::dvec3 irradiance{0.0};      // Σ radiance · max(N·L, 0) · V + ambient(N) · occlusion
  std::vector<double> visibility;  // per light: 1 lit, 0 shadowed or facing away (casters),
                                   // the mean hair transmittance between (through hair), or
                                   // the GPU map's mean transmittance; always 1 for lights
                                   // that cast no shadow
};

// One hair surface a ray crosses: where, and its colour (linear) and alpha there.
struct HairLayer {
  SurfaceHit hit;
  glm::dvec4 color{0.0};
};

class ReferenceScene {
 public:
  // `gpu_visibility`: shadow the map's light with the GPU's shadow map instead of rays, and
  // no other light (the GPU shadows only its first caster). Throws std::invalid_argument when
  // its light index or sizes do not fit.
  explicit ReferenceScene(const Scene& scene,
                          std::shared_ptr<const ShadowVisibilityMap> gpu_visibility = nullptr);

  // The closest opaque surface (hair is not opaque: see hairLayers).
  std::optional<SurfaceHit> trace(const Ray& ray, bool cull_back_faces) const;
  // Every hair surface on the ray with t in (t_min, t_max), front to back, both faces (at most
  // kMaxHairLayers).
  std::vector<HairLayer> hairLayers(const Ray& ray) const;
  static constexpr int kMaxHairLayers = 64;
  // Base colour factor times the base-colour texture (sRGB decoded, bilinear, repeating) at
  // the hit: the hair's colour and alpha.
  glm::dvec4 baseColor(const SurfaceHit& hit) const;
  // The mesh's vertex normals (through the model's normal matrix) interpolated and normalised;
  // zero where they cancel or are not finite, the way the shaders treat such normals.
  glm::dvec3 shadingNormal(const SurfaceHit& hit) const;
  glm::dvec2 uv0(const SurfaceHit& hit) const;
  // E at a surface point: every light, shadowed (see the top of this file) when it casts
  // shadows, plus the scene's ambient, unshadowed, times `ambient_occlusion` (the material's
  // glTF occlusion at the point, 1 without a map), as the irradiance and final passes add it.
  SurfaceIrradiance irradiance(const SurfaceHit& hit, const glm::dvec3& normal,
                               double ambient_occlusion = 1.0) const;
  // A point on object `object`'s triangle `triangle` at barycentrics (u, v).
  SurfaceHit surfacePoint(std::uint32_t object, std::uint32_t triangle, double u, double v) const;

  const Scene& scene() const { return *scene_; }
  std::size_t triangleCount() const { return triangle_object_.size(); }
  // World-space corners of object `object`'s triangle `triangle`.
  BvhTriangle worldTriangle(std::uint32_t object, std::uint32_t triangle) const;

  struct Light {
    glm::dvec3 direction{0.0};  // unit, towards the light (zero for a zero-length input)
    glm::dvec3 radiance{0.0};
    bool casts_shadow = false;
  };
  const std::vector<Light>& lights() const { return lights_; }

  // The scene's ambient in double precision, `up` normalised (zero for a zero-length input).
  struct Ambient {
    glm::dvec3 sky{0.0};
    glm::dvec3 ground{0.0};
    glm::dvec3 up{0.0};
    // AmbientLight::irradiance's closed form.
    glm::dvec3 irradiance(const glm::dvec3& n) const {
      return ground + (sky - ground) * (0.5 + 0.5 * glm::dot(n, up));
    }
  };
  const Ambient& ambient() const { return ambient_; }

 private:
  struct ObjectGeometry {
    std::vector<glm::dvec3> positions;  // world
    std::vector<glm::dvec3> normals;    // normal matrix · n, not renormalised (as the GPU)
    const Mesh* mesh = nullptr;
    std::uint32_t first_global_triangle = 0;
  };
  // Whether opaque geometry blocks `ray` (its direction set) from `hit`; sets its origin.
  bool blocked(const SurfaceHit& hit, bool hair, Ray* ray) const;

  const Scene* scene_;
  std::vector<ObjectGeometry> objects_;
  std::vector<std::uint32_t> triangle_object_;  // global triangle → object
  std::vector<std::uint32_t> triangle_local_;   // global triangle → triangle in its mesh
  std::vector<Light> lights_;
  Ambient ambient_;
  std::shared_ptr<const ShadowVisibilityMap> gpu_visibility_;
  std::vector<std::uint32_t> hair_object_;  // hair hierarchy's triangle → object
  std::vector<std::uint32_t> hair_local_;
  double ray_offset_m_ = 1e-6;
  TriangleBvh bvh_;
  TriangleBvh hair_bvh_;
};

}  // namespace skin
