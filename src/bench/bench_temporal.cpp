#include "bench/bench_temporal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "render/camera_rig.hpp"
#include "render/renderer.hpp"

namespace skin {

const char* temporalMotionName(TemporalMotion motion) {
  switch (motion) {
    case TemporalMotion::kCameraOrbit:
      return "orbit";
    case TemporalMotion::kLightRotation:
      return "light";
  }
  return "?";
}

RenderSettings temporalReferenceSettings(const RenderSettings& settings, const GlCapabilities& caps,
                                         int scale) {
  if (scale < 1) {
    throw std::invalid_argument("temporal reference: scale " + std::to_string(scale) +
                                " is below 1");
  }
  RenderSettings reference = settings;
  const int limit = caps.max_texture_size > 0 ? caps.max_texture_size : 4096;
  reference.light_map_size = std::min(settings.light_map_size * scale, limit);
  reference.shadow_map_size = std::min(settings.shadow_map_size * scale, limit);
  // Culling is a per-frame choice of which texels to shade: the reference shades them all.
  reference.cull = false;
  return reference;
}

namespace {

int keyLightIndex(const std::vector<DirectionalLight>& lights) {
  for (std::size_t i = 0; i < lights.size(); ++i) {
    if (lights[i].casts_shadow) return static_cast<int>(i);
  }
  return lights.empty() ? -1 : 0;
}

}  // namespace

MotionFrames renderMotion(const GlCapabilities& caps, const Scene& scene,
                          const RenderSettings& settings, TemporalMotion motion,
                          const TemporalOptions& options) {
  if (options.frames < 2) {
    throw std::invalid_argument("temporal: " + std::to_string(options.frames) +
                                " frames make no pair");
  }
  Renderer renderer(caps, scene, settings);
  // The start pose is the renderer's own framing, as an orbit about the head's centre.
  const OrbitCamera start = orbitOf(renderer.camera(), renderer.headCenter());
  const std::vector<DirectionalLight> start_lights = renderer.lights();
  const int key = keyLightIndex(start_lights);
  auto pose = [&](int k) {
    const double turn_deg = options.step_deg * k;
    if (motion == TemporalMotion::kCameraOrbit) {
      OrbitCamera orbit = start;
      orbit.orbit_deg += turn_deg;
      renderer.setCamera(orbitCameraAround(renderer.headCenter(), renderer.headRadius(), orbit));
    } else {
      if (k == 0 || key < 0) {
        // The camera as an orbit too, so both motions start from the same picture.
        renderer.setCamera(orbitCameraAround(renderer.headCenter(), renderer.headRadius(), start));
      }
      if (key < 0) return;
      std::vector<DirectionalLight> lights = start_lights;
      const glm::dmat4 turn =
          glm::rotate(glm::dmat4(1.0), glm::radians(turn_deg), glm::dvec3(0.0, 1.0, 0.0));
      lights[key].direction =
          glm::vec3(turn * glm::dvec4(glm::dvec3(start_lights[key].direction), 0.0));
      renderer.setLights(lights);
    }
  };
  MotionFrames frames;
  for (int k = -std::max(options.warmup, 0); k < options.frames; ++k) {
    pose(std::max(k, 0));
    renderer.renderFrame();
    if (k < 0) continue;
    frames.images.push_back(renderer.finalImageLinear(/*diffuse_only=*/true));
    frames.cameras.push_back(renderer.camera());
  }
  return frames;
}

TemporalMeasure measureTemporalStability(const GlCapabilities& caps, const Scene& scene,
                                         const RenderSettings& settings, TemporalMotion motion,
                                         const TemporalOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  TemporalMeasure result;
  result.reference = temporalReferenceSettings(settings, caps, options.reference_scale);
  const MotionFrames test = renderMotion(caps, scene, settings, motion, options);
  const MotionFrames reference = renderMotion(caps, scene, result.reference, motion, options);
  const std::vector<Camera> cameras = motion == TemporalMotion::kCameraOrbit
                                          ? reference.cameras
                                          : std::vector<Camera>{reference.cameras.front()};
  const auto masks = skinPixelMasks(scene, cameras, settings.width, settings.height);
  result.errors =
      temporalErrors(test.images, reference.images, masks, settings.width, settings.height);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace skin
