#include "app/render_command.hpp"

#include <sys/stat.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>

#include "app/cli_common.hpp"
#include "app/render_frames.hpp"
#include "base/image_io.hpp"

namespace skin {
namespace {

// What the board and preset decide unless the command line says otherwise.
void addSettingsOverrideOptions(CLI::App& command, SettingsOverrides* o) {
  static const std::map<std::string, Technique> kTechniques = {
      {"texture-space", Technique::kTextureSpace},
      {"plain", Technique::kPlain},
      {"preintegrated", Technique::kPreintegrated}};
  static const std::map<std::string, LightMapFormatPreference> kFormats = {
      {"auto", LightMapFormatPreference::kAuto},
      {"rgba16f", LightMapFormatPreference::kRgba16f},
      {"rgba8", LightMapFormatPreference::kRgba8}};
  command
      .add_option("--technique", o->technique,
                  "texture-space (light map + Poisson blur), plain (direct Lambert, the "
                  "baseline without subsurface scattering) or preintegrated (Penner & "
                  "Borshukov's curvature lookup of the same skin profile)")
      ->transform(CLI::CheckedTransformer(kTechniques, CLI::ignore_case))
      ->default_str("texture-space");
  addSizeOption(command, &o->size, "from the board: 800x480 on generic-mesa");
  command
      .add_option("--lightmap", o->light_map_size,
                  "Light-map size in texels per side (up to GL_MAX_TEXTURE_SIZE)")
      ->check(CLI::Range(1, 16384))
      ->default_str("from the preset");
  command
      .add_option("--lightmap-format", o->light_map_format,
                  "Light-map format: auto (RGBA16F where renderable, else RGBA8), rgba16f, rgba8")
      ->transform(CLI::CheckedTransformer(kFormats, CLI::ignore_case))
      ->default_str("from the board");
  command.add_option("--blur-passes", o->blur_passes, "Poisson-disc blur passes (0..64)")
      ->check(CLI::Range(0, 64))
      ->default_str("from the preset");
  command
      .add_option("--taps", o->poisson_taps,
                  "Poisson-disc taps per blur pass, the centre not counted (1..32)")
      ->check(CLI::Range(1, 32))
      ->default_str("from the preset");
  command.add_option("--shadow-map", o->shadow_map_size, "Shadow-map size in texels (16..8192)")
      ->check(CLI::Range(16, 8192))
      ->default_str("from the preset");
  command.add_flag_callback(
      "--no-dilation", [o] { o->dilation = false; },
      "Do not dilate charts in the first blur pass (shows seams)");
  command
      .add_option("--blur-scale", o->blur_radius_scale,
                  "Scale on the blur radii fitted to the skin profile (1 = physical)")
      ->check(CLI::Range(0.0f, 100.0f))
      ->default_str("1");
  command.add_flag_callback(
      "--no-cull", [o] { o->cull = false; }, "Turn texture-space culling off (for comparison)");
  command.add_flag_callback(
      "--diffuse-only", [o] { o->diffuse_only = true; },
      "Draw albedo x diffuse only, no specular (to compare the diffuse model alone)");
  addMsaaOption(command, &o->msaa_samples);
}

void addOutputOptions(CLI::App& command, RenderOptions* o) {
  command.add_option("--frames", o->frames, "Frames to render (timings report the median)")
      ->check(CLI::Range(1, 1000000))
      ->default_str("1");
  command.add_option("--out", o->out, "Output PNG")->default_str("skinrender.png");
  command.add_option("--dump-dir", o->dump_dir,
                     "Write every stage of the last frame as PNG here: shadow map, light map "
                     "before blur and after each blur pass, stretch map, final image");
  command.add_option("--stats-json", o->stats_json,
                     "Write platform, GL_RENDERER, light-map format and per-frame pass timings");
  command.add_flag("-v,--verbose", o->verbose, "Say every platform fallback step tried");
}

void addCameraOptions(CLI::App& command, RenderOptions* o) {
  command
      .add_option("--camera-distance", o->camera_distance_m,
                  "Camera distance from the head's centre in metres (default: the scene's)")
      ->check(CLI::PositiveNumber);
  command
      .add_option("--camera-orbit", o->camera_orbit_deg,
                  "Camera angle around the vertical axis in degrees; 180 looks at the back")
      ->check(CLI::Range(-36000.0, 36000.0));
  command
      .add_option("--camera-elevation", o->camera_elevation_deg,
                  "Camera height above the head's centre, in degrees")
      ->check(CLI::Range(-89.9, 89.9));
  command.add_flag("--camera-look-away", o->camera_look_away,
                   "Point the camera away from the head (it is behind the camera)");
  command
      .add_option("--orbit-speed", o->orbit_speed_deg_s,
                  "Orbit the camera around the head, degrees per second (with --frames: frame n "
                  "is n / the board's target_fps seconds in)")
      ->check(CLI::Range(-360.0, 360.0));
  command
      .add_option("--light-dir", o->light_dir,
                  "Direction towards the key (shadow-casting) light, X,Y,Z in the scene's frame")
      ->delimiter(',')
      ->expected(3);
}

void ensureDirectory(const std::string& dir) {
  struct stat info {};
  if (stat(dir.c_str(), &info) == 0) {
    if (!S_ISDIR(info.st_mode))
      throw BadOption("--dump-dir " + dir + ": exists and is not a directory");
    return;
  }
  if (mkdir(dir.c_str(), 0755) != 0) {
    throw BadOption("--dump-dir " + dir + ": cannot create (" + std::strerror(errno) + ")");
  }
}

// What the resolver decided, as the user reads it.
void reportSetup(const ContextSetup& setup) {
  printWarnings(setup.warnings);
  if (setup.quality.qualityOverridesSwitch()) {
    std::cerr << "skinrender: --quality " << setup.quality.preset()
              << " overrides the quality switch (not read)\n";
  }
  std::cerr << "skinrender: board " << setup.board.name << ", preset " << setup.quality.preset()
            << "\n";
}

// --light-dir turns the scene's shadow caster (else its first light) towards the direction.
void aimKeyLight(const std::vector<double>& light_dir, Scene* scene) {
  if (light_dir.empty()) return;
  const glm::vec3 dir(light_dir[0], light_dir[1], light_dir[2]);
  if (!(glm::length(dir) > 0.0f) || !std::isfinite(glm::length(dir))) {
    throw BadOption("--light-dir: needs a non-zero finite direction X,Y,Z");
  }
  auto key = std::find_if(scene->lights.begin(), scene->lights.end(),
                          [](const DirectionalLight& l) { return l.casts_shadow; });
  if (key == scene->lights.end()) key = scene->lights.begin();
  if (key == scene->lights.end()) throw BadOption("--light-dir: the scene has no light");
  key->direction = glm::normalize(dir);
}

void writeImage(const std::string& path, const RenderSettings& settings, const Renderer& renderer) {
  try {
    writePng(path, settings.width, settings.height, 4, renderer.finalImageRgba8());
  } catch (const std::runtime_error& e) {
    throw BadOption(std::string("--out: ") + e.what());
  }
}

void writeStats(const std::string& path, const nlohmann::json& report) {
  std::ofstream out(path);
  out << report.dump(2) << "\n";
  if (!out) throw BadOption("--stats-json " + path + ": cannot write");
}

int renderCommand(const RenderOptions& options) {
  BoardSetup before = resolveBeforeContext(options.setup);
  const HeadlessContext gl = openHeadlessContext(before.platform, options.verbose);
  SimulatedClock frame_clock;  // the --gpio-script's time: frame n at n / target_fps
  ContextSetup setup = resolveForContext(std::move(before), options.setup, gl.caps, &frame_clock);
  reportSetup(setup);
  checkSettingsFitContext(setup.settings, gl.caps);
  if (!options.dump_dir.empty()) ensureDirectory(options.dump_dir);

  Scene scene = loadSceneOrDefault(options.scene_path, options.sidecar);
  aimKeyLight(options.light_dir, &scene);
  RenderFrames frames(options, gl.caps, std::move(scene), &setup, &frame_clock);
  frames.run();

  writeImage(options.out, setup.settings, frames.renderer());
  std::cerr << "skinrender: wrote " << options.out << " (" << setup.settings.width << "x"
            << setup.settings.height << "), median frame " << frames.medianFrameMs() << " ms ("
            << frames.renderer().timingMethod() << ")\n";
  if (!options.stats_json.empty()) writeStats(options.stats_json, frames.statsReport(*gl.context));
  return 0;
}

}  // namespace

void addRenderOptions(CLI::App& command, RenderOptions* o) {
  addPlatformOption(command, &o->setup.platform);
  addBoardOption(command, &o->setup.board);
  command.add_option("--quality", o->setup.quality.preset,
                     "Quality preset of the board (e.g. low, medium, high); overrides the GPIO "
                     "quality switch. Default: the switch position, else the board's default");
  command.add_option("--gpio-script", o->setup.quality.gpio_script,
                     "Drive the quality switch from a script of timed edges instead of GPIO lines "
                     "(lines '<time_ms> <line> <0|1>'; frame n is at n*1000/target_fps ms)");
  addSceneOptions(command, &o->scene_path, &o->sidecar);
  addSettingsOverrideOptions(command, &o->setup.overrides);
  addOutputOptions(command, o);
  addCameraOptions(command, o);
}

int runRender(const RenderOptions& options) {
  return reportFailures([&] { return renderCommand(options); });
}

}  // namespace skin
