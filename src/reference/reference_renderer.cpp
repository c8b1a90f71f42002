#include "reference/reference_renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <thread>

#include "base/tone_map.hpp"
#include "reference/reference_cache.hpp"
#include "reference/reference_scene.hpp"
#include "reference/reference_shading.hpp"
#include "reference/surface_diffusion.hpp"
#include "scene/skin_profile.hpp"

// The cache key's guard against a changed reference: CMake hashes the sources into this
// header in the build tree (see referenceSourceHash; the root CMakeLists.txt).
#include <reference_source_sha256.hpp>  // generated: not a layer header
#ifndef SKIN_REFERENCE_SOURCE_SHA256
#error SKIN_REFERENCE_SOURCE_SHA256 must come from CMake (file(SHA256) over the reference sources)
#endif

namespace skin {
namespace {

namespace rs = reference_shading;

// Runs body(i) for i in [0, count) on `threads` threads, handing out chunks of `chunk`.
template <typename Body>
void parallelFor(std::size_t count, int threads, std::size_t chunk, const Body& body) {
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (;;) {
      const std::size_t begin = next.fetch_add(chunk);
      if (begin >= count) return;
      const std::size_t end = std::min(count, begin + chunk);
      for (std::size_t i = begin; i < end; ++i) body(i);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

// An 8-bit image decoded once to linear values with its mip chain, sampled the way the GPU's
// GL_LINEAR_MIPMAP_LINEAR sampler with GL_REPEAT does: the level from the screen-space uv
// derivatives (GLES 3.0 §3.8.10, ρ = the larger of the two axes' texel-space lengths), bilinear
// at texel centres in the two nearest levels, blended. Levels are 2x2 box averages in linear
// space, as Mesa's glGenerateMipmap does for sRGB textures. v = 0 is image row 0.
class LinearTexture {
 public:
  LinearTexture() = default;
  LinearTexture(const Image& image, bool srgb) {
    Level base{image.width, image.height, {}};
    base.texels.resize(static_cast<std::size_t>(base.width) * base.height);
    double decode[256];
    for (int i = 0; i < 256; ++i) decode[i] = srgb ? srgbDecode(i / 255.0) : i / 255.0;
    for (int y = 0; y < base.height; ++y) {
      for (int x = 0; x < base.width; ++x) {
        glm::dvec3 c;
        for (int k = 0; k < 3; ++k) {
          // One- and two-channel images are grey, as the GPU upload expands them.
          c[k] = decode[image.at(x, y, image.channels >= 3 ? k : 0)];
        }
        base.texels[static_cast<std::size_t>(y) * base.width + x] = c;
      }
    }
    levels_.push_back(std::move(base));
    while (levels_.back().width > 1 || levels_.back().height > 1) {
      const Level& up = levels_.back();
      Level down{std::max(1, up.width / 2), std::max(1, up.height / 2), {}};
      down.texels.resize(static_cast<std::size_t>(down.width) * down.height);
      for (int y = 0; y < down.height; ++y) {
        for (int x = 0; x < down.width; ++x) {
          const int x0 = std::min(2 * x, up.width - 1), x1 = std::min(2 * x + 1, up.width - 1);
          const int y0 = std::min(2 * y, up.height - 1), y1 = std::min(2 * y + 1, up.height - 1);
          down.texels[static_cast<std::size_t>(y) * down.width + x] =
              0.25 * (up.at(x0, y0) + up.at(x1, y0) + up.at(x0, y1) + up.at(x1, y1));
        }
      }
      levels_.push_back(std::move(down));
    }
  }
  bool empty() const { return levels_.empty(); }
  // `duv_dx`, `duv_dy`: how uv changes from one pixel to the next along x and y.
  glm::dvec3 sample(const glm::dvec2& uv, const glm::dvec2& duv_dx,
                    const glm::dvec2& duv_dy) const {
    const glm::dvec2 size(levels_[0].width, levels_[0].height);
    const double rho = std::max(glm::length(duv_dx * size), glm::length(duv_dy * size));
    const double lambda = std::log2(rho);
    const double max_level = static_cast<double>(levels_.size() - 1);
    // Magnification, or derivatives that are not finite: the base level, bilinear.
    if (!(lambda > 0.0)) return bilinear(levels_[0], uv);
    const double level = std::isfinite(lambda) ? std::min(lambda, max_level) : max_level;
    const auto lo = static_cast<std::size_t>(std::floor(level));
    const std::size_t hi = std::min(lo + 1, levels_.size() - 1);
    return glm::mix(bilinear(levels_[lo], uv), bilinear(levels_[hi], uv),
                    level - std::floor(level));
  }

 private:
  struct Level {
    int width = 0;
    int height = 0;
    std::vector<glm::dvec3> texels;
    const glm::dvec3& at(int x, int y) const {
      return texels[static_cast<std::size_t>(y) * width + x];
    }
  };
  static glm::dvec3 bilinear(const Level& l, const glm::dvec2& uv) {
    const double fx = uv.x * l.width - 0.5;
    const double fy = uv.y * l.height - 0.5;
    const double x0 = std::floor(fx), y0 = std::floor(fy);
    const double ax = fx - x0, ay = fy - y0;
    const auto wrap = [](double i, int n) {
      const double m = std::fmod(i, static_cast<double>(n));
      return static_cast<int>(m < 0 ? m + n : m) % n;
    };
    const int xa = wrap(x0, l.width), xb = wrap(x0 + 1, l.width);
    const int ya = wrap(y0, l.height), yb = wrap(y0 + 1, l.height);
    return glm::mix(glm::mix(l.at(xa, ya), l.at(xb, ya), ax),
                    glm::mix(l.at(xa, yb), l.at(xb, yb), ax), ay);
  }
  std::vector<Level> levels_;
};

// A kernel-size map as the GPU's blur reads it (gpu_scene.cpp uploads its red channel as R8,
// GL_LINEAR, no mipmaps, CLAMP_TO_EDGE; poisson_blur.frag scales it by 255/128): the
// multiplier m = bilinear(red) / 128 at the base level, 128 = 1x.
class KernelMultiplierMap {
 public:
  KernelMultiplierMap() = default;
  explicit KernelMultiplierMap(const Image& image)
      : width_(image.width),
        height_(image.height),
        red_(static_cast<std::size_t>(width_) * height_) {
    for (std::size_t i = 0; i < red_.size(); ++i) {
      red_[i] = image.pixels[i * static_cast<std::size_t>(image.channels)];
      max_ = std::max(max_, red_[i] / 128.0);
    }
  }
  bool empty() const { return red_.empty(); }
  double maxMultiplier() const { return max_; }
  double sample(const glm::dvec2& uv) const {
    if (empty() || !std::isfinite(uv.x) || !std::isfinite(uv.y)) return 1.0;
    const double fx = uv.x * width_ - 0.5, fy = uv.y * height_ - 0.5;
    const double x0 = std::floor(fx), y0 = std::floor(fy);
    const double ax = fx - x0, ay = fy - y0;
    const auto at = [&](double x, double y) {
      const int xi = static_cast<int>(std::clamp(x, 0.0, width_ - 1.0));
      const int yi = static_cast<int>(std::clamp(y, 0.0, height_ - 1.0));
      return static_cast<double>(red_[static_cast<std::size_t>(yi) * width_ + xi]);
    };
    const double top = (1.0 - ax) * at(x0, y0) + ax * at(x0 + 1.0, y0);
    const double bottom = (1.0 - ax) * at(x0, y0 + 1.0) + ax * at(x0 + 1.0, y0 + 1.0);
    return ((1.0 - ay) * top + ay * bottom) / 128.0;
  }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> red_;
  double max_ = 0.0;
};

// Where a ray crosses the plane of `hit`'s triangle, as barycentrics (u, v) of that plane
// (outside the triangle too): the ray differential that gives the GPU's uv derivatives.
std::optional<glm::dvec2> planeBarycentrics(const BvhTriangle& tri, const Ray& ray) {
  const glm::dvec3 e1 = tri.b - tri.a, e2 = tri.c - tri.a;
  const glm::dvec3 n = glm::cross(e1, e2);
  const double denom = glm::dot(ray.direction, n);
  const double nn = glm::dot(n, n);
  if (!(std::abs(denom) > 1e-300) || !(nn > 0.0)) return std::nullopt;
  const double t = glm::dot(tri.a - ray.origin, n) / denom;
  const glm::dvec3 q = ray.origin + t * ray.direction - tri.a;
  const glm::dvec2 uv(glm::dot(glm::cross(q, e2), n) / nn, glm::dot(glm::cross(e1, q), n) / nn);
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return std::nullopt;
  return uv;
}

struct ObjectShading {
  glm::dvec3 base_color{1.0};
  LinearTexture albedo;
  LinearTexture specular;
  LinearTexture occlusion;          // glTF occlusionTexture: scales the ambient only
  KernelMultiplierMap kernel_size;  // skin only: scales the profile
  double occlusion_strength = 1.0;
  double roughness = 0.45;
  double specular_intensity = 0.35;
  bool skin = false;

  // glTF's occlusion, 1 + strength · (sample − 1), as lighting.glsl's ambientOcclusion; zero
  // derivatives sample the base level, as the surface samples (no pixel footprint) need.
  double ambientOcclusion(const glm::dvec2& uv, const glm::dvec2& duv_dx = glm::dvec2(0.0),
                          const glm::dvec2& duv_dy = glm::dvec2(0.0)) const {
    if (occlusion.empty() || !std::isfinite(uv.x) || !std::isfinite(uv.y)) return 1.0;
    return 1.0 + occlusion_strength * (occlusion.sample(uv, duv_dx, duv_dy).r - 1.0);
  }
};

bool isFinitePoint(const glm::dvec2& uv) {
  return std::isfinite(uv.x) && std::isfinite(uv.y);
}

void validate(const ReferenceOptions& o) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("reference: " + what);
  };
  if (o.width <= 0 || o.height <= 0 || o.width > 16384 || o.height > 16384) {
    fail("size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
         " is outside 1..16384");
  }
  if (!(o.sample_spacing_mm >= 0.01 && o.sample_spacing_mm <= 100.0)) {
    fail("sample_spacing_mm " + std::to_string(o.sample_spacing_mm) + " is outside 0.01..100");
  }
  if (!(o.cutoff_sigmas >= 1.0 && o.cutoff_sigmas <= 10.0)) {
    fail("cutoff_sigmas " + std::to_string(o.cutoff_sigmas) + " is outside 1..10");
  }
  if (!(o.delta_variance_mm2 >= 0.0 && o.delta_variance_mm2 < 100.0)) {
    fail("delta_variance_mm2 " + std::to_string(o.delta_variance_mm2) + " is outside 0..100");
  }
}

void validate(const Scene& scene, const ReferenceOptions& o) {
  validate(o);
  if (o.gpu_visibility) checkShadowVisibilityMap(*o.gpu_visibility, scene.lights.size());
}

void hashImage(Fnv1a64& h, const std::optional<Image>& image) {
  h.value(image.has_value());
  if (!image) return;
  h.value(image->width);
  h.value(image->height);
  h.value(image->channels);
  h.value(image->pixels.size());
  h.bytes(image->pixels.data(), image->pixels.size());
}

template <typename T>
void hashVector(Fnv1a64& h, const std::vector<T>& v) {
  h.value(v.size());
  h.bytes(v.data(), v.size() * sizeof(T));
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string defaultReferenceCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    return std::string(xdg) + "/skin-es";
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return std::string(home) + "/.cache/skin-es";
  }
  return {};
}

const char* referenceSourceHash() {
  return SKIN_REFERENCE_SOURCE_SHA256;
}

std::uint64_t referenceKey(const Scene& scene, const ReferenceOptions& options) {
  Fnv1a64 h;
  const std::string source_hash = referenceSourceHash();
  h.value(source_hash.size());
  h.bytes(source_hash.data(), source_hash.size());
  h.value(skinProfileGaussians().size());
  for (const SkinProfileGaussian& g : skinProfileGaussians()) {
    h.value(g.variance_mm2);
    h.value(g.weight);
  }
  h.value(options.width);
  h.value(options.height);
  h.value(options.sample_spacing_mm);
  h.value(options.cutoff_sigmas);
  h.value(options.delta_variance_mm2);
  h.value(options.background);
  h.value(options.exposure);
  h.value(options.scatter);
  h.value(options.diffuse_only);
  h.value(options.gpu_visibility != nullptr);
  if (const ShadowVisibilityMap* map = options.gpu_visibility.get()) {
    h.value(map->light);
    h.value(map->world_to_shadow);
    h.value(map->size);
    hashVector(h, map->depth);
    h.value(map->hair_size);
    hashVector(h, map->hair_opacity_rgb);
    h.value(map->normal_offset_m);
  }
  h.value(scene.objects.size());
  for (const SceneObject& object : scene.objects) {
    h.value(object.role);
    h.value(object.model);
    const Mesh& mesh = object.mesh;
    hashVector(h, mesh.positions);
    hashVector(h, mesh.normals);
    hashVector(h, mesh.uv0);
    hashVector(h, mesh.indices);
    const Material& m = object.material;
    h.value(m.base_color_factor);
    h.value(m.roughness);
    h.value(m.specular_intensity);
    hashImage(h, m.base_color);
    hashImage(h, m.specular_map);
    hashImage(h, m.occlusion_map);
    hashImage(h, m.kernel_size_map);
    h.value(m.occlusion_strength);
  }
  h.value(scene.lights.size());
  for (const DirectionalLight& l : scene.lights) {
    h.value(l.direction);
    h.value(l.color);
    h.value(l.intensity);
    h.value(l.casts_shadow);
  }
  h.value(scene.ambient.sky_irradiance);
  h.value(scene.ambient.ground_irradiance);
  h.value(scene.ambient.up);
  const Camera& c = scene.camera;
  h.value(c.position);
  h.value(c.target);
  h.value(c.up);
  h.value(c.vertical_fov_deg);
  h.value(c.near_m);
  h.value(c.far_m);
  return h.digest();
}

ReferenceImage renderReference(const Scene& scene, const ReferenceOptions& options) {
  validate(scene, options);
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t key = referenceKey(scene, options);
  std::string cache_path;
  if (options.use_cache) {
    const std::string dir =
        options.cache_dir.empty() ? defaultReferenceCacheDir() : options.cache_dir;
    if (!dir.empty()) cache_path = referenceCachePath(dir, key, options.width, options.height);
  }
  if (!cache_path.empty()) {
    ReferenceImage cached;
    if (loadCachedReference(cache_path, key, &cached)) {
      cached.from_cache = true;
      cached.cache_path = cache_path;
      cached.seconds = secondsSince(start);
      return cached;
    }
  }

  const int threads = std::max(1, options.threads);
  const ReferenceScene traced(scene, options.gpu_visibility);
  std::vector<ObjectShading> shading(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Material& m = scene.objects[o].material;
    ObjectShading& s = shading[o];
    s.base_color = glm::dvec3(glm::vec3(m.base_color_factor));
    if (m.base_color && !m.base_color->empty()) s.albedo = LinearTexture(*m.base_color, true);
    if (m.specular_map && !m.specular_map->empty()) {
      s.specular = LinearTexture(*m.specular_map, false);
    }
    if (m.occlusion_map && !m.occlusion_map->empty()) {
      s.occlusion = LinearTexture(*m.occlusion_map, false);
    }
    s.occlusion_strength = m.occlusion_strength;
    s.roughness = m.roughness;
    s.specular_intensity = m.specular_intensity;
    s.skin = scene.objects[o].role == MeshRole::kSkin;
    if (s.skin && m.kernel_size_map && !m.kernel_size_map->empty()) {
      s.kernel_size = KernelMultiplierMap(*m.kernel_size_map);
    }
  }

  // 1. Primary rays through pixel centres, clipped to the near and far planes exactly as the
  // GPU's frustum: each ray runs from the near plane (t = 0) to the far plane (t = 1).
  const int width = options.width;
  const int height = options.height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  const Camera& camera = scene.camera;
  const glm::dvec3 eye(camera.position);
  const glm::dmat4 view = glm::lookAt(eye, glm::dvec3(camera.target), glm::dvec3(camera.up));
  const glm::dmat4 projection =
      glm::perspective(glm::radians(static_cast<double>(camera.vertical_fov_deg)),
                       static_cast<double>(width) / height, static_cast<double>(camera.near_m),
                       static_cast<double>(camera.far_m));
  const glm::dmat4 clip_to_world = glm::inverse(projection * view);
  const auto pixelRay = [&](double x, double row) {
    const double ndc_x = x / width * 2.0 - 1.0;
    const double ndc_y = 1.0 - row / height * 2.0;  // row 0 is the top
    const glm::dvec4 n = clip_to_world * glm::dvec4(ndc_x, ndc_y, -1.0, 1.0);
    const glm::dvec4 f = clip_to_world * glm::dvec4(ndc_x, ndc_y, 1.0, 1.0);
    Ray ray;
    ray.origin = glm::dvec3(n) / n.w;
    ray.direction = glm::dvec3(f) / f.w - ray.origin;
    ray.t_min = 0.0;
    ray.t_max = 1.0;
    return ray;
  };
  std::vector<std::optional<SurfaceHit>> hits(pixels);
  parallelFor(pixels, threads, 256, [&](std::size_t i) {
    const double x = static_cast<double>(i % static_cast<std::size_t>(width)) + 0.5;
    const double row = static_cast<double>(i / static_cast<std::size_t>(width)) + 0.5;
    hits[i] = traced.trace(pixelRay(x, row), true);
  });

  // 2. Surface samples on every skin triangle, each with its irradiance (none without scatter:
  // M = E(p) needs no neighbours).
  struct PlacedSample {
    std::uint32_t object, triangle;
    TrianglePoint point;
  };
  std::vector<PlacedSample> placed;
  {
    const double spacing_m = options.sample_spacing_mm * 1e-3;
    std::vector<TrianglePoint> points;
    for (std::uint32_t o = 0; o < scene.objects.size() && options.scatter; ++o) {
      if (!shading[o].skin) continue;
      const Mesh& mesh = scene.objects[o].mesh;
      for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
        const std::uint32_t* idx = &mesh.indices[3 * static_cast<std::size_t>(t)];
        const std::size_t n = mesh.positions.size();
        if (idx[0] >= n || idx[1] >= n || idx[2] >= n) continue;
        const BvhTriangle tri = traced.worldTriangle(o, t);
        points.clear();
        placeTriangleSamples(tri.a, tri.b, tri.c, spacing_m, points);
        for (const TrianglePoint& p : points) placed.push_back({o, t, p});
      }
    }
  }
  // Millimetres about the scene's centre, so the gather's distances keep every digit.
  const glm::dvec3 origin_m(worldBounds(scene).center());
  std::vector<DiffusionSample> samples(placed.size());
  parallelFor(placed.size(), threads, 1024, [&](std::size_t i) {
    const PlacedSample& p = placed[i];
    const SurfaceHit hit = traced.surfacePoint(p.object, p.triangle, p.point.u, p.point.v);
    samples[i].position_mm = (hit.position - origin_m) * 1e3;
    samples[i].area_mm2 = p.point.area * 1e6;
    const double occlusion = shading[p.object].ambientOcclusion(traced.uv0(hit));
    samples[i].irradiance = traced.irradiance(hit, traced.shadingNormal(hit), occlusion).irradiance;
  });
  placed = {};
  DiffusionOptions diffusion_options;
  diffusion_options.cutoff_sigmas = options.cutoff_sigmas;
  diffusion_options.delta_variance_mm2 = options.delta_variance_mm2;
  // The widest profile any skin point asks for: 1 where a skin object has no map.
  diffusion_options.max_multiplier = 0.0;
  for (const ObjectShading& s : shading) {
    if (!s.skin) continue;
    diffusion_options.max_multiplier =
        std::max(diffusion_options.max_multiplier,
                 s.kernel_size.empty() ? 1.0 : s.kernel_size.maxMultiplier());
  }
  const SurfaceDiffusion diffusion(samples, diffusion_options);
  samples = {};

  // 3. Shade each pixel: albedo · M + Σ radiance · specular · V (no specular when
  // diffuse_only), tone map, sRGB.
  ReferenceImage image;
  image.width = width;
  image.height = height;
  image.key = key;
  image.surface_samples = diffusion.sampleCount();
  image.linear_rgb.resize(3 * pixels);
  image.srgb_rgba.resize(4 * pixels);
  image.mask.assign(pixels, 0);
  const double exposure = options.exposure;
  // Σ over lights of the final pass's specular lobe, each light dimmed by its visibility.
  const auto specularOfAllLights = [&](const glm::dvec3& n, const glm::dvec3& v, double roughness,
                                       double rho_s, const SurfaceIrradiance& e) {
    glm::dvec3 specular(0.0);
    if (options.diffuse_only) return specular;
    const auto& lights = traced.lights();
    for (std::size_t l = 0; l < lights.size(); ++l) {
      specular +=
          lights[l].radiance *
          (rs::kelemenSzirmayKalos(n, lights[l].direction, v, roughness, rho_s) * e.visibility[l]);
    }
    return specular;
  };
  parallelFor(pixels, threads, 64, [&](std::size_t i) {
    glm::dvec3 color(options.background);
    bool tone_mapped = false;
    if (hits[i]) {
      const SurfaceHit& hit = *hits[i];
      const ObjectShading& s = shading[hit.object];
      const glm::dvec3 n = traced.shadingNormal(hit);
      const glm::dvec3 v = glm::normalize(eye - hit.position);
      const glm::dvec2 uv = traced.uv0(hit);
      glm::dvec3 albedo = s.base_color;
      double rho_s = s.specular_intensity;
      double occlusion = 1.0;
      if (isFinitePoint(uv) && (!s.albedo.empty() || !s.specular.empty() || !s.occlusion.empty())) {
        // uv one pixel to the right and one down, on the plane of the hit triangle.
        const double x = static_cast<double>(i % static_cast<std::size_t>(width)) + 0.5;
        const double row = static_cast<double>(i / static_cast<std::size_t>(width)) + 0.5;
        const BvhTriangle tri = traced.worldTriangle(hit.object, hit.triangle);
        glm::dvec2 duv_dx(1e9), duv_dy(1e9);  // no differential: the coarsest level
        SurfaceHit moved = hit;
        if (const auto b = planeBarycentrics(tri, pixelRay(x + 1.0, row))) {
          moved.u = b->x;
          moved.v = b->y;
          duv_dx = traced.uv0(moved) - uv;
        }
        if (const auto b = planeBarycentrics(tri, pixelRay(x, row + 1.0))) {
          moved.u = b->x;
          moved.v = b->y;
          duv_dy = traced.uv0(moved) - uv;
        }
        if (!s.albedo.empty()) albedo *= s.albedo.sample(uv, duv_dx, duv_dy);
        if (!s.specular.empty()) rho_s *= s.specular.sample(uv, duv_dx, duv_dy).r;
        occlusion = s.ambientOcclusion(uv, duv_dx, duv_dy);
      }
      // The ambient at the pixel with the pixel's occlusion: the delta Gaussians' share of
      // skin (the wide ones gather the surface samples) and all of the rest's diffuse.
      const SurfaceIrradiance e = traced.irradiance(hit, n, occlusion);
      // The kernel-size multiplier at p's uv0, as the light-map texel at p reads it.
      const glm::dvec3 diffused =
          s.skin && options.scatter
              ? diffusion.diffusedIrradiance((hit.position - origin_m) * 1e3, e.irradiance,
                                             s.kernel_size.sample(uv))
              : e.irradiance;
      color = (albedo * diffused + specularOfAllLights(n, v, s.roughness, rho_s, e)) * exposure;
      tone_mapped = true;
      if (s.skin) {
        const bool thin =
            !s.kernel_size.empty() && s.kernel_size.sample(uv) >= kThinSkinKernelMultiplier;
        image.mask[i] = thin ? kMaskThinSkin : kMaskSkin;
      }
    }
    glm::dvec3 display;
    for (int c = 0; c < 3; ++c) {
      image.linear_rgb[3 * i + c] = static_cast<float>(color[c]);
      // The background is the clear colour: sRGB-encoded, not tone mapped.
      display[c] = srgbEncode(tone_mapped ? toneMap(color[c]) : color[c]);
    }
    // Hair in front, blended over back to front on the encoded colour, as the final pass
    // blends its cards into the 8-bit image. Pixels it covers are not skin to measure.
    Ray ray = pixelRay(static_cast<double>(i % static_cast<std::size_t>(width)) + 0.5,
                       static_cast<double>(i / static_cast<std::size_t>(width)) + 0.5);
    if (hits[i]) ray.t_max = hits[i]->t;
    const std::vector<HairLayer> layers = traced.hairLayers(ray);
    double transmitted = 1.0;
    for (auto it = layers.rbegin(); it != layers.rend(); ++it) {
      const ObjectShading& s = shading[it->hit.object];
      glm::dvec3 n = traced.shadingNormal(it->hit);
      const glm::dvec3 v = glm::normalize(eye - it->hit.position);
      if (glm::dot(n, v) < 0.0) n = -n;  // cards are seen from both sides
      const SurfaceIrradiance e =
          traced.irradiance(it->hit, n, s.ambientOcclusion(traced.uv0(it->hit)));
      const glm::dvec3 hair = glm::dvec3(it->color) * e.irradiance +
                              specularOfAllLights(n, v, s.roughness, s.specular_intensity, e);
      const double alpha = std::clamp(it->color.a, 0.0, 1.0);
      for (int c = 0; c < 3; ++c) {
        const double encoded = srgbEncode(toneMap(hair[c] * exposure));
        display[c] = alpha * encoded + (1.0 - alpha) * display[c];
      }
      transmitted *= 1.0 - alpha;
    }
    if (transmitted < 0.98) image.mask[i] = 0;
    for (int c = 0; c < 3; ++c) image.srgb_rgba[4 * i + c] = rs::toUnorm8(display[c]);
    image.srgb_rgba[4 * i + 3] = 255;
  });
  image.compute_seconds = secondsSince(start);
  image.seconds = image.compute_seconds;
  if (!cache_path.empty()) {
    image.cache_path = cache_path;
    const std::string error = storeCachedReference(cache_path, image);
    if (!error.empty()) image.warnings.push_back(error);
  }
  return image;
}

}  // namespace skin
