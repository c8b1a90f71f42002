#include "reference/reference_renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <thread>

#include "reference/reference_cache.hpp"
#include "reference/reference_scene.hpp"
#include "reference/reference_shading.hpp"
#include "reference/surface_diffusion.hpp"

namespace skin {
namespace {

namespace rs = reference_shading;

// Bump when the algorithm changes what it computes, so old cache files stop matching.
constexpr std::uint32_t kReferenceAlgorithmVersion = 1;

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

// An 8-bit image decoded once to linear values, sampled bilinearly with GL_REPEAT wrapping at
// texel centres, the way the GPU's sampler addresses it (v = 0 is image row 0).
class LinearTexture {
 public:
  LinearTexture() = default;
  LinearTexture(const Image& image, bool srgb) : width_(image.width), height_(image.height) {
    texels_.resize(static_cast<std::size_t>(width_) * height_);
    double decode[256];
    for (int i = 0; i < 256; ++i) decode[i] = srgb ? rs::srgbDecode(i / 255.0) : i / 255.0;
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        glm::dvec3 c;
        for (int k = 0; k < 3; ++k) {
          // One- and two-channel images are grey, as the GPU upload expands them.
          c[k] = decode[image.at(x, y, image.channels >= 3 ? k : 0)];
        }
        texels_[static_cast<std::size_t>(y) * width_ + x] = c;
      }
    }
  }
  bool empty() const { return texels_.empty(); }
  glm::dvec3 sample(const glm::dvec2& uv) const {
    const double fx = uv.x * width_ - 0.5;
    const double fy = uv.y * height_ - 0.5;
    const double x0 = std::floor(fx), y0 = std::floor(fy);
    const double ax = fx - x0, ay = fy - y0;
    const auto wrap = [](double i, int n) {
      const double m = std::fmod(i, static_cast<double>(n));
      return static_cast<int>(m < 0 ? m + n : m);
    };
    const int xa = wrap(x0, width_), xb = wrap(x0 + 1, width_);
    const int ya = wrap(y0, height_), yb = wrap(y0 + 1, height_);
    const auto at = [&](int x, int y) { return texels_[static_cast<std::size_t>(y) * width_ + x]; };
    return glm::mix(glm::mix(at(xa, ya), at(xb, ya), ax), glm::mix(at(xa, yb), at(xb, yb), ax), ay);
  }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<glm::dvec3> texels_;
};

struct ObjectShading {
  glm::dvec3 base_color{1.0};
  LinearTexture albedo;
  LinearTexture specular;
  double roughness = 0.45;
  double specular_intensity = 0.35;
  bool skin = false;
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

std::uint64_t referenceKey(const Scene& scene, const ReferenceOptions& options) {
  Fnv1a64 h;
  h.value(kReferenceAlgorithmVersion);
  h.value(options.width);
  h.value(options.height);
  h.value(options.sample_spacing_mm);
  h.value(options.cutoff_sigmas);
  h.value(options.delta_variance_mm2);
  h.value(options.background);
  h.value(options.exposure);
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
  }
  h.value(scene.lights.size());
  for (const DirectionalLight& l : scene.lights) {
    h.value(l.direction);
    h.value(l.color);
    h.value(l.intensity);
    h.value(l.casts_shadow);
  }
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
  validate(options);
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
  const ReferenceScene traced(scene);
  std::vector<ObjectShading> shading(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Material& m = scene.objects[o].material;
    ObjectShading& s = shading[o];
    s.base_color = glm::dvec3(glm::vec3(m.base_color_factor));
    if (m.base_color && !m.base_color->empty()) s.albedo = LinearTexture(*m.base_color, true);
    if (m.specular_map && !m.specular_map->empty()) {
      s.specular = LinearTexture(*m.specular_map, false);
    }
    s.roughness = m.roughness;
    s.specular_intensity = m.specular_intensity;
    s.skin = scene.objects[o].role == MeshRole::kSkin;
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
  std::vector<std::optional<SurfaceHit>> hits(pixels);
  parallelFor(pixels, threads, 256, [&](std::size_t i) {
    const int x = static_cast<int>(i % static_cast<std::size_t>(width));
    const int row = static_cast<int>(i / static_cast<std::size_t>(width));
    const double ndc_x = (x + 0.5) / width * 2.0 - 1.0;
    const double ndc_y = 1.0 - (row + 0.5) / height * 2.0;  // row 0 is the top
    const glm::dvec4 n = clip_to_world * glm::dvec4(ndc_x, ndc_y, -1.0, 1.0);
    const glm::dvec4 f = clip_to_world * glm::dvec4(ndc_x, ndc_y, 1.0, 1.0);
    Ray ray;
    ray.origin = glm::dvec3(n) / n.w;
    ray.direction = glm::dvec3(f) / f.w - ray.origin;
    ray.t_min = 0.0;
    ray.t_max = 1.0;
    hits[i] = traced.trace(ray, true);
  });

  // 2. Surface samples on every skin triangle, each with its irradiance.
  struct PlacedSample {
    std::uint32_t object, triangle;
    TrianglePoint point;
  };
  std::vector<PlacedSample> placed;
  {
    const double spacing_m = options.sample_spacing_mm * 1e-3;
    std::vector<TrianglePoint> points;
    for (std::uint32_t o = 0; o < scene.objects.size(); ++o) {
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
    samples[i].irradiance = traced.irradiance(hit, traced.shadingNormal(hit)).irradiance;
  });
  placed = {};
  DiffusionOptions diffusion_options;
  diffusion_options.cutoff_sigmas = options.cutoff_sigmas;
  diffusion_options.delta_variance_mm2 = options.delta_variance_mm2;
  const SurfaceDiffusion diffusion(samples, diffusion_options);
  samples = {};

  // 3. Shade each pixel: albedo · M + Σ radiance · specular · V, tone map, sRGB.
  ReferenceImage image;
  image.width = width;
  image.height = height;
  image.key = key;
  image.surface_samples = diffusion.sampleCount();
  image.linear_rgb.resize(3 * pixels);
  image.srgb_rgba.resize(4 * pixels);
  image.mask.assign(pixels, 0);
  const double exposure = options.exposure;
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
      if (isFinitePoint(uv)) {
        if (!s.albedo.empty()) albedo *= s.albedo.sample(uv);
        if (!s.specular.empty()) rho_s *= s.specular.sample(uv).r;
      }
      const SurfaceIrradiance e = traced.irradiance(hit, n);
      const glm::dvec3 diffused =
          s.skin ? diffusion.diffusedIrradiance((hit.position - origin_m) * 1e3, e.irradiance)
                 : e.irradiance;
      glm::dvec3 specular(0.0);
      const auto& lights = traced.lights();
      for (std::size_t l = 0; l < lights.size(); ++l) {
        specular += lights[l].radiance *
                    (rs::kelemenSzirmayKalos(n, lights[l].direction, v, s.roughness, rho_s) *
                     e.visibility[l]);
      }
      color = (albedo * diffused + specular) * exposure;
      tone_mapped = true;
      if (s.skin) image.mask[i] = 255;
    }
    for (int c = 0; c < 3; ++c) {
      image.linear_rgb[3 * i + c] = static_cast<float>(color[c]);
      // The background is the clear colour: sRGB-encoded, not tone mapped.
      const double display = tone_mapped ? rs::toneMap(color[c]) : color[c];
      image.srgb_rgba[4 * i + c] = rs::toUnorm8(rs::srgbEncode(display));
    }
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
