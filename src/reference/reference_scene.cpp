#include "reference/reference_scene.hpp"

#include <cmath>

#include "base/tone_map.hpp"

namespace skin {
namespace {

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

ReferenceScene::ReferenceScene(const Scene& scene,
                               std::shared_ptr<const ShadowVisibilityMap> gpu_visibility)
    : scene_(&scene), gpu_visibility_(std::move(gpu_visibility)) {
  if (gpu_visibility_) checkShadowVisibilityMap(*gpu_visibility_, scene.lights.size());
  std::vector<BvhTriangle> triangles;
  std::vector<BvhTriangle> hair_triangles;
  glm::dvec3 lo(1e300), hi(-1e300);
  for (std::uint32_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& object = scene.objects[o];
    const Mesh& mesh = object.mesh;
    const glm::dmat4 model(object.model);
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(model)));
    ObjectGeometry geometry;
    geometry.mesh = &mesh;
    geometry.first_global_triangle = static_cast<std::uint32_t>(triangle_object_.size());
    geometry.positions.reserve(mesh.positions.size());
    for (const glm::vec3& p : mesh.positions) {
      geometry.positions.push_back(glm::dvec3(model * glm::dvec4(glm::dvec3(p), 1.0)));
    }
    for (const glm::vec3& n : mesh.normals)
      geometry.normals.push_back(normal_matrix * glm::dvec3(n));
    const std::size_t vertex_count = mesh.positions.size();
    for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
      const std::uint32_t* idx = &mesh.indices[3 * static_cast<std::size_t>(t)];
      if (idx[0] >= vertex_count || idx[1] >= vertex_count || idx[2] >= vertex_count) continue;
      const BvhTriangle tri{geometry.positions[idx[0]], geometry.positions[idx[1]],
                            geometry.positions[idx[2]]};
      if (!finite(tri.a) || !finite(tri.b) || !finite(tri.c)) continue;
      lo = glm::min(lo, glm::min(tri.a, glm::min(tri.b, tri.c)));
      hi = glm::max(hi, glm::max(tri.a, glm::max(tri.b, tri.c)));
      if (object.role == MeshRole::kHair) {
        hair_triangles.push_back(tri);
        hair_object_.push_back(o);
        hair_local_.push_back(t);
        continue;
      }
      triangles.push_back(tri);
      triangle_object_.push_back(o);
      triangle_local_.push_back(t);
    }
    objects_.push_back(std::move(geometry));
  }
  // Shadow rays start this far off the surface: far above double rounding at the scene's size,
  // far below anything the profile or a pixel resolves (1 µm for a 0.2 m head).
  if (!triangles.empty() || !hair_triangles.empty()) {
    ray_offset_m_ = std::max(1e-5 * glm::length(hi - lo), 1e-9);
  }
  bvh_ = TriangleBvh(std::move(triangles));
  hair_bvh_ = TriangleBvh(std::move(hair_triangles));
  for (const DirectionalLight& light : scene.lights) {
    Light l;
    const glm::dvec3 d(light.direction);
    const double len = glm::length(d);
    l.direction = len > 0.0 && std::isfinite(len) ? d / len : glm::dvec3(0.0);
    l.radiance = glm::dvec3(light.color) * static_cast<double>(light.intensity);
    l.casts_shadow = light.casts_shadow;
    lights_.push_back(l);
  }
  ambient_.sky = glm::dvec3(scene.ambient.sky_irradiance);
  ambient_.ground = glm::dvec3(scene.ambient.ground_irradiance);
  const glm::dvec3 up(scene.ambient.up);
  const double up_length = glm::length(up);
  ambient_.up = up_length > 0.0 && std::isfinite(up_length) ? up / up_length : glm::dvec3(0.0);
}

BvhTriangle ReferenceScene::worldTriangle(std::uint32_t object, std::uint32_t triangle) const {
  const ObjectGeometry& g = objects_[object];
  const std::uint32_t* idx = &g.mesh->indices[3 * static_cast<std::size_t>(triangle)];
  return {g.positions[idx[0]], g.positions[idx[1]], g.positions[idx[2]]};
}

SurfaceHit ReferenceScene::surfacePoint(std::uint32_t object, std::uint32_t triangle, double u,
                                        double v) const {
  const BvhTriangle tri = worldTriangle(object, triangle);
  SurfaceHit hit;
  hit.object = object;
  hit.triangle = triangle;
  hit.u = u;
  hit.v = v;
  hit.position = tri.a * (1.0 - u - v) + tri.b * u + tri.c * v;
  const glm::dvec3 n = glm::cross(tri.b - tri.a, tri.c - tri.a);
  const double len = glm::length(n);
  hit.geometric_normal = len > 0.0 ? n / len : glm::dvec3(0.0);
  return hit;
}

std::optional<SurfaceHit> ReferenceScene::trace(const Ray& ray, bool cull_back_faces) const {
  const std::optional<RayHit> h = bvh_.closestHit(ray, cull_back_faces);
  if (!h) return std::nullopt;
  SurfaceHit hit =
      surfacePoint(triangle_object_[h->triangle], triangle_local_[h->triangle], h->u, h->v);
  hit.t = h->t;
  return hit;
}

std::vector<HairLayer> ReferenceScene::hairLayers(const Ray& ray) const {
  std::vector<HairLayer> layers;
  if (hair_bvh_.triangleCount() == 0) return layers;
  Ray rest = ray;
  while (static_cast<int>(layers.size()) < kMaxHairLayers) {
    const std::optional<RayHit> h = hair_bvh_.closestHit(rest, false);
    if (!h) break;
    HairLayer layer;
    layer.hit = surfacePoint(hair_object_[h->triangle], hair_local_[h->triangle], h->u, h->v);
    layer.hit.t = h->t;
    layer.color = baseColor(layer.hit);
    layers.push_back(layer);
    // On past this hit; the step is tiny against any card spacing, far above rounding.
    const double length = glm::length(ray.direction);
    rest.t_min = h->t + (length > 0.0 ? ray_offset_m_ / length : 1e-12);
  }
  return layers;
}

glm::dvec4 ReferenceScene::baseColor(const SurfaceHit& hit) const {
  const Material& m = scene_->objects[hit.object].material;
  glm::dvec4 c(m.base_color_factor);
  if (!m.base_color || m.base_color->empty()) return c;
  const Image& image = *m.base_color;
  const glm::dvec2 uv = uv0(hit);
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return c;
  // Bilinear with repeat, texel centres at half-integers, as GL_REPEAT + GL_LINEAR.
  const double x = uv.x * image.width - 0.5, y = uv.y * image.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  auto wrap = [](double v, int n) {
    const long long i = static_cast<long long>(v) % n;
    return static_cast<int>(i < 0 ? i + n : i);
  };
  glm::dvec4 texel(0.0);
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      const int tx = wrap(fx + dx, image.width), ty = wrap(fy + dy, image.height);
      const double w = (dx ? ax : 1.0 - ax) * (dy ? ay : 1.0 - ay);
      glm::dvec4 t;
      for (int k = 0; k < 3; ++k) {
        const double v = image.at(tx, ty, image.channels >= 3 ? k : 0) / 255.0;
        t[k] = srgbDecode(v);
      }
      t.a = image.channels == 4 || image.channels == 2
                ? image.at(tx, ty, image.channels - 1) / 255.0
                : 1.0;
      texel += w * t;
    }
  }
  return c * texel;
}

glm::dvec3 ReferenceScene::shadingNormal(const SurfaceHit& hit) const {
  const ObjectGeometry& g = objects_[hit.object];
  const std::uint32_t* idx = &g.mesh->indices[3 * static_cast<std::size_t>(hit.triangle)];
  if (g.normals.size() != g.positions.size()) return glm::dvec3(0.0);
  const glm::dvec3 n = g.normals[idx[0]] * (1.0 - hit.u - hit.v) + g.normals[idx[1]] * hit.u +
                       g.normals[idx[2]] * hit.v;
  const double len = glm::length(n);
  if (!(len > 1e-8) || !std::isfinite(len)) return glm::dvec3(0.0);
  return n / len;
}

glm::dvec2 ReferenceScene::uv0(const SurfaceHit& hit) const {
  const ObjectGeometry& g = objects_[hit.object];
  const Mesh& mesh = *g.mesh;
  if (mesh.uv0.size() != mesh.positions.size()) return glm::dvec2(0.0);
  const std::uint32_t* idx = &mesh.indices[3 * static_cast<std::size_t>(hit.triangle)];
  return glm::dvec2(mesh.uv0[idx[0]]) * (1.0 - hit.u - hit.v) +
         glm::dvec2(mesh.uv0[idx[1]]) * hit.u + glm::dvec2(mesh.uv0[idx[2]]) * hit.v;
}

bool ReferenceScene::blocked(const SurfaceHit& hit, bool hair, Ray* ray) const {
  const double g_dot_l = glm::dot(hit.geometric_normal, ray->direction);
  if (hair) {
    // Cards have no inside: start on the light's side, off the card itself.
    ray->origin =
        hit.position + hit.geometric_normal * (g_dot_l >= 0.0 ? ray_offset_m_ : -ray_offset_m_);
    return bvh_.occluded(*ray, true);
  }
  // Outside the surface (see the header). Leaving it, the ray sees its own triangle as a back
  // face; entering it (the smooth normal faces the light, the flat triangle does not), its
  // first front face is where it enters the body: its own triangle, or within a lateral
  // offset of an edge the neighbour. Past that entry, the body's own faces are back faces.
  ray->origin = hit.position + hit.geometric_normal * ray_offset_m_;
  if (g_dot_l >= 0.0) return bvh_.occluded(*ray, true);
  const std::optional<RayHit> entry = bvh_.closestHit(*ray, true);
  if (!entry) return false;
  Ray past = *ray;
  past.t_min = entry->t;
  return bvh_.occluded(past, true, entry->triangle);
}

SurfaceIrradiance ReferenceScene::irradiance(const SurfaceHit& hit, const glm::dvec3& normal,
                                             double ambient_occlusion) const {
  SurfaceIrradiance result;
  result.visibility.assign(lights_.size(), 1.0);
  result.irradiance = ambient_.irradiance(normal) * ambient_occlusion;
  const bool hair = scene_->objects[hit.object].role == MeshRole::kHair;
  for (std::size_t i = 0; i < lights_.size(); ++i) {
    const Light& light = lights_[i];
    const double n_dot_l = glm::dot(normal, light.direction);
    const bool gpu_shadowed = gpu_visibility_ && static_cast<int>(i) == gpu_visibility_->light;
    if (!light.casts_shadow || (gpu_visibility_ && !gpu_shadowed)) {
      if (n_dot_l > 0.0) result.irradiance += light.radiance * n_dot_l;
      continue;
    }
    // Facing away: self-shadowed, no ray needed (nothing downstream uses light from behind).
    if (!(n_dot_l > 0.0)) {
      result.visibility[i] = 0.0;
      continue;
    }
    if (gpu_shadowed) {
      const glm::dvec3 transmittance =
          gpu_visibility_->transmittance(hit.position + normal * gpu_visibility_->normal_offset_m);
      result.visibility[i] = (transmittance.r + transmittance.g + transmittance.b) / 3.0;
      result.irradiance += light.radiance * n_dot_l * transmittance;
      continue;
    }
    Ray ray;
    ray.direction = light.direction;
    if (blocked(hit, hair, &ray)) {
      result.visibility[i] = 0.0;
      continue;
    }
    glm::dvec3 transmittance(1.0);
    for (const HairLayer& layer : hairLayers(ray)) {
      transmittance *= glm::clamp(
          glm::dvec3(1.0) - layer.color.a * (glm::dvec3(1.0) - glm::dvec3(layer.color)), 0.0, 1.0);
    }
    result.visibility[i] = (transmittance.r + transmittance.g + transmittance.b) / 3.0;
    result.irradiance += light.radiance * n_dot_l * transmittance;
  }
  return result;
}

}  // namespace skin
