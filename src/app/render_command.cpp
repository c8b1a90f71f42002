#include "app/render_command.hpp"

#include "app/cli_common.hpp"
#include "app/stage_files.hpp"

#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>

#include "base/image_io.hpp"
#include "config/board_catalog.hpp"
#include "config/board_config.hpp"
#include "control/quality_switch.hpp"
#include "control/scripted_line_source.hpp"
#include "gl/capabilities.hpp"
#include "gl/gl.hpp"
#include "gl/objects.hpp"
#include "passes/blur_kernel.hpp"
#include "render/camera_rig.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/input_error.hpp"

namespace skin {
namespace {

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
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

}  // namespace

void addRenderOptions(CLI::App& command, RenderOptions* o) {
  static const std::map<std::string, Technique> kTechniques = {
      {"texture-space", Technique::kTextureSpace},
      {"plain", Technique::kPlain},
      {"preintegrated", Technique::kPreintegrated}};
  static const std::map<std::string, LightMapFormatPreference> kFormats = {
      {"auto", LightMapFormatPreference::kAuto},
      {"rgba16f", LightMapFormatPreference::kRgba16f},
      {"rgba8", LightMapFormatPreference::kRgba8}};
  addPlatformOption(command, &o->platform);
  command
      .add_option("--technique", o->settings.technique,
                  "texture-space (light map + Poisson blur), plain (direct Lambert, the "
                  "baseline without subsurface scattering) or preintegrated (Penner & "
                  "Borshukov's curvature lookup of the same skin profile)")
      ->transform(CLI::CheckedTransformer(kTechniques, CLI::ignore_case))
      ->default_str("texture-space");
  command.add_option("--scene", o->scene_path,
                     "glTF 2.0 file (.gltf/.glb) to render instead of the built-in head");
  command
      .add_option_function<std::string>(
          "--size",
          [o](const std::string& text) {
            std::sscanf(text.c_str(), "%dx%d", &o->settings.width, &o->settings.height);
            if (text.find('X') != std::string::npos) {
              std::sscanf(text.c_str(), "%dX%d", &o->settings.width, &o->settings.height);
            }
          },
          "Output size WIDTHxHEIGHT")
      ->check(sizeValidator())
      ->default_str("from the board: 800x480 on generic-mesa");
  command
      .add_option("--lightmap", o->settings.light_map_size,
                  "Light-map size in texels per side (up to GL_MAX_TEXTURE_SIZE)")
      ->check(CLI::Range(1, 16384))
      ->default_str("from the preset");
  command
      .add_option("--lightmap-format", o->settings.light_map_format,
                  "Light-map format: auto (RGBA16F where renderable, else RGBA8), rgba16f, rgba8")
      ->transform(CLI::CheckedTransformer(kFormats, CLI::ignore_case))
      ->default_str("from the board");
  command.add_option("--blur-passes", o->settings.blur_passes, "Poisson-disc blur passes (0..64)")
      ->check(CLI::Range(0, 64))
      ->default_str("from the preset");
  command
      .add_option("--taps", o->settings.poisson_taps,
                  "Poisson-disc taps per blur pass, the centre not counted (1..32)")
      ->check(CLI::Range(1, 32))
      ->default_str("from the preset");
  command
      .add_option("--shadow-map", o->settings.shadow_map_size,
                  "Shadow-map size in texels (16..8192)")
      ->check(CLI::Range(16, 8192))
      ->default_str("from the preset");
  command.add_flag("--no-dilation{false}", o->settings.dilation,
                   "Do not dilate charts in the first blur pass (shows seams)");
  command
      .add_option("--blur-scale", o->settings.blur_radius_scale,
                  "Scale on the blur radii fitted to the skin profile (1 = physical)")
      ->check(CLI::Range(0.0f, 100.0f))
      ->default_str("1");
  command.add_option("--frames", o->frames, "Frames to render (timings report the median)")
      ->check(CLI::Range(1, 1000000))
      ->default_str("1");
  command.add_option("--out", o->out, "Output PNG")->default_str("skinrender.png");
  command.add_option("--dump-dir", o->dump_dir,
                     "Write every stage of the last frame as PNG here: shadow map, light map "
                     "before blur and after each blur pass, stretch map, final image");
  command.add_option("--stats-json", o->stats_json,
                     "Write platform, GL_RENDERER, light-map format and per-frame pass timings");
  command
      .add_option("--board", o->board,
                  "Board config: a shipped board name (see `skinrender boards`) or a JSON file")
      ->default_str("generic-mesa");
  command.add_option("--quality", o->quality,
                     "Quality preset of the board (e.g. low, medium, high); overrides the GPIO "
                     "quality switch. Default: the switch position, else the board's default");
  command.add_option("--gpio-script", o->gpio_script,
                     "Drive the quality switch from a script of timed edges instead of GPIO lines "
                     "(lines '<time_ms> <line> <0|1>'; frame n is at n*1000/target_fps ms)");
  command.add_option("--sidecar", o->sidecar,
                     "Side-car JSON for --scene: mesh roles and external maps (default: "
                     "<scene>.skin.json next to the file)");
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
      .add_option("--orbit-speed", o->orbit_speed_deg,
                  "Orbit the camera by this many degrees per frame (with --frames)")
      ->check(CLI::Range(-360.0, 360.0));
  command
      .add_option("--light-dir", o->light_dir,
                  "Direction towards the key (shadow-casting) light, X,Y,Z in the scene's frame")
      ->delimiter(',')
      ->expected(3);
  command.add_flag("--no-cull{false}", o->settings.cull,
                   "Turn texture-space culling off (for comparison)");
  command.add_flag("-v,--verbose", o->verbose, "Say every platform fallback step tried");
}

void noteExplicitOptions(const CLI::App& command, RenderOptions* options) {
  for (const CLI::Option* option : command.get_options()) {
    if (option->count() > 0) options->explicit_options.insert(option->get_name());
  }
}

namespace {

// Command line over preset over board: what the user typed always wins, and the frame plan
// never sees where a value came from.
RenderSettings settingsFor(const RenderOptions& options, const BoardConfig& board,
                           const QualityPreset& preset) {
  RenderSettings from_board = options.settings;
  applyBoard(board, &from_board);
  applyPreset(preset, &from_board);
  RenderSettings s = options.settings;
  auto given = [&](const char* name) { return options.explicit_options.count(name) > 0; };
  if (!given("--size")) {
    s.width = from_board.width;
    s.height = from_board.height;
  }
  if (!given("--lightmap")) s.light_map_size = from_board.light_map_size;
  if (!given("--lightmap-format")) s.light_map_format = from_board.light_map_format;
  if (!given("--blur-passes")) s.blur_passes = from_board.blur_passes;
  if (!given("--taps")) s.poisson_taps = from_board.poisson_taps;
  if (!given("--shadow-map")) s.shadow_map_size = from_board.shadow_map_size;
  if (!given("--no-dilation")) s.dilation = from_board.dilation;
  s.hair_shadows = from_board.hair_shadows;
  s.lod_medium_distance_m = from_board.lod_medium_distance_m;
  s.lod_far_distance_m = from_board.lod_far_distance_m;
  s.lod_medium_blur_passes = from_board.lod_medium_blur_passes;
  s.lod_hysteresis = from_board.lod_hysteresis;
  return s;
}

PlatformChoice platformFor(const RenderOptions& options, const BoardConfig& board) {
  if (options.explicit_options.count("--platform")) return options.platform;
  switch (board.egl_platform) {
    case EglPlatformPreference::kEgl:
      return PlatformChoice::kEgl;
    case EglPlatformPreference::kOsmesa:
      return PlatformChoice::kOsMesa;
    case EglPlatformPreference::kAuto:
      break;
  }
  return PlatformChoice::kAuto;
}

}  // namespace

namespace {

int renderCommand(const RenderOptions& options) {
  BoardConfig board = resolveBoardConfig(options.board);
  if (!options.quality.empty()) board.preset(options.quality);  // bad names fail before GL
  std::vector<std::string> attempts;
  std::unique_ptr<GlContext> context;
  try {
    context = createHeadlessContext(platformFor(options, board), &attempts);
  } catch (const PlatformError& e) {
    for (const auto& line : attempts) std::cerr << "skinrender: tried " << line << "\n";
    std::cerr << "skinrender: " << e.what() << "\n";
    return 1;
  }
  if (options.verbose) {
    for (const auto& line : attempts) std::cerr << "skinrender: tried " << line << "\n";
  }
  const GlCapabilities caps = detectCapabilities(*context);
  std::cerr << "skinrender: platform " << context->platformName() << " (" << context->detail()
            << "), GL_RENDERER " << caps.renderer << ", " << caps.version << "\n";

  for (const auto& w : fitBoardToLimits(&board, gpuLimitsOf(caps))) {
    std::cerr << "skinrender: warning: " << w << "\n";
  }

  // The quality: --quality, else the switch's position, else the board's default.
  SimulatedClock clock;
  std::unique_ptr<QualitySwitch> quality_switch;
  std::string preset_name = board.default_preset;
  if (!options.quality.empty()) {
    preset_name = board.preset(options.quality).name;
    if (board.quality_switch.enabled || !options.gpio_script.empty()) {
      std::cerr << "skinrender: --quality " << preset_name
                << " overrides the quality switch (not read)\n";
    }
  } else if (!options.gpio_script.empty() || board.quality_switch.enabled) {
    std::unique_ptr<GpioLineSource> source;
    int64_t start_ns = 0;
    if (!options.gpio_script.empty()) {
      if (!board.quality_switch.enabled) {
        throw BadOption("--gpio-script " + options.gpio_script + ": board " + board.name +
                        " has no quality switch wired");
      }
      try {
        source = loadScriptedLineSource(options.gpio_script, &clock);
      } catch (const std::invalid_argument& e) {
        throw BadOption(std::string("--gpio-script ") + e.what());
      }
    } else {
      source = makeSystemLineSource();
      start_ns = monotonicNowNs();
    }
    quality_switch = std::make_unique<QualitySwitch>(board, std::move(source), start_ns);
    for (const auto& w : quality_switch->takeWarnings()) {
      std::cerr << "skinrender: warning: " << w << "\n";
    }
    preset_name = quality_switch->currentPreset();
  }
  RenderSettings settings = settingsFor(options, board, board.preset(preset_name));
  std::cerr << "skinrender: board " << board.name << ", preset " << preset_name << "\n";
  if (settings.light_map_size > caps.max_texture_size) {
    throw BadOption("--lightmap " + std::to_string(settings.light_map_size) +
                    ": larger than this context's GL_MAX_TEXTURE_SIZE " +
                    std::to_string(caps.max_texture_size));
  }
  if (settings.shadow_map_size > caps.max_texture_size) {
    throw BadOption("--shadow-map " + std::to_string(settings.shadow_map_size) +
                    ": larger than GL_MAX_TEXTURE_SIZE " + std::to_string(caps.max_texture_size));
  }
  if (settings.width > caps.max_renderbuffer_size || settings.height > caps.max_renderbuffer_size) {
    throw BadOption("--size " + std::to_string(settings.width) + "x" +
                    std::to_string(settings.height) + ": larger than GL_MAX_RENDERBUFFER_SIZE " +
                    std::to_string(caps.max_renderbuffer_size));
  }
  if (!options.dump_dir.empty()) ensureDirectory(options.dump_dir);

  Scene scene = loadSceneOrDefault(options.scene_path, options.sidecar);

  if (!options.light_dir.empty()) {
    const glm::vec3 dir(options.light_dir[0], options.light_dir[1], options.light_dir[2]);
    if (!(glm::length(dir) > 0.0f) || !std::isfinite(glm::length(dir))) {
      throw BadOption("--light-dir: needs a non-zero finite direction X,Y,Z");
    }
    auto key = std::find_if(scene.lights.begin(), scene.lights.end(),
                            [](const DirectionalLight& l) { return l.casts_shadow; });
    if (key == scene.lights.end()) key = scene.lights.begin();
    if (key == scene.lights.end()) throw BadOption("--light-dir: the scene has no light");
    key->direction = glm::normalize(dir);
  }
  auto renderer = std::make_unique<Renderer>(caps, scene, settings);
  // Camera options orbit the head's centre; without them the scene's camera stays.
  const bool orbit_camera = options.camera_distance_m > 0.0 ||
                            options.explicit_options.count("--camera-orbit") ||
                            options.explicit_options.count("--camera-elevation") ||
                            options.camera_look_away || options.orbit_speed_deg != 0.0;
  OrbitCamera orbit = orbitOf(scene.camera, renderer->headCenter());
  if (options.camera_distance_m > 0.0) orbit.distance_m = options.camera_distance_m;
  if (options.explicit_options.count("--camera-orbit")) orbit.orbit_deg = options.camera_orbit_deg;
  if (options.explicit_options.count("--camera-elevation")) {
    orbit.elevation_deg = options.camera_elevation_deg;
  }
  orbit.look_away = options.camera_look_away;
  if (orbit_camera) {
    scene.camera = orbitCameraAround(renderer->headCenter(), renderer->headRadius(), orbit);
    renderer->setCamera(scene.camera);
  }
  for (const auto& w : renderer->warnings()) std::cerr << "skinrender: warning: " << w << "\n";
  std::cerr << "skinrender: light map " << renderer->lightMapFormat().name << ", plan "
            << renderer->plan().describe() << "\n";
  const double frame_period_ms = 1000.0 / std::max(board.target_fps, 1);

  nlohmann::json frames = nlohmann::json::array();
  std::vector<double> frame_ms;
  std::map<std::string, std::vector<double>> pass_ms;
  for (int f = 0; f < options.frames; ++f) {
    const bool last = f + 1 == options.frames;
    // A switch change takes effect at the frame boundary: the next frame is whole in the
    // new preset, and the old preset's targets are released before the new ones exist.
    if (quality_switch) {
      clock.setMs(f * frame_period_ms);
      const int64_t now = options.gpio_script.empty() ? monotonicNowNs() : clock.nowNs();
      if (auto change = quality_switch->pollPresetChange(now)) {
        preset_name = *change;
        settings = settingsFor(options, board, board.preset(preset_name));
        renderer.reset();
        renderer = std::make_unique<Renderer>(caps, scene, settings);
        renderer->setCamera(scene.camera);
        std::cerr << "skinrender: frame " << f << ": quality switch selects preset " << preset_name
                  << " (" << renderer->plan().describe() << ")\n";
      }
      for (const auto& w : quality_switch->takeWarnings()) {
        std::cerr << "skinrender: warning: " << w << "\n";
      }
    }
    if (options.orbit_speed_deg != 0.0 && f > 0) {
      orbit.orbit_deg += options.orbit_speed_deg;
      scene.camera = orbitCameraAround(renderer->headCenter(), renderer->headRadius(), orbit);
      renderer->setCamera(scene.camera);
    }
    StageFiles stage_files(options.dump_dir);
    const bool dump = last && !options.dump_dir.empty();
    const FrameStats stats = renderer->renderFrame(dump ? &stage_files : nullptr);
    nlohmann::json passes = nlohmann::json::array();
    std::map<std::string, int> seen;
    for (const PassTiming& p : stats.passes) {
      passes.push_back({{"name", p.pass}, {"ms", p.ms}});
      const int k = seen[p.pass]++;
      pass_ms[p.pass + (p.pass == "blur" ? "#" + std::to_string(k) : "")].push_back(p.ms);
    }
    frames.push_back({{"frame", f},
                      {"preset", preset_name},
                      {"light_map_size", renderer->plan().light_map_size},
                      {"render_target_bytes", renderer->renderTargetBytes()},
                      {"lod", lodName(stats.lod)},
                      {"lightmap_reused", stats.light_map_reused},
                      {"frustum_culled", stats.frustum_culled},
                      {"texel_fraction", stats.texel_fraction},
                      {"equivalent_distance_m", stats.equivalent_distance_m},
                      {"passes", passes},
                      {"gpu_ms", stats.gpu_ms},
                      {"cpu_ms", stats.cpu_ms}});
    // The first frame includes shader compilation and first-use costs (as kmscube/glmark2
    // do, it is left out of the medians when there are more frames).
    if (f > 0 || options.frames == 1) frame_ms.push_back(stats.gpu_ms);
  }
  const std::vector<std::uint8_t> image = renderer->finalImageRgba8();
  try {
    writePng(options.out, settings.width, settings.height, 4, image);
  } catch (const std::runtime_error& e) {
    throw BadOption(std::string("--out: ") + e.what());
  }

  nlohmann::json summary_passes = nlohmann::json::object();
  for (auto& [name, values] : pass_ms) {
    if (values.size() > 1) values.erase(values.begin());
    summary_passes[name] = median(values);
  }
  std::cerr << "skinrender: wrote " << options.out << " (" << settings.width << "x"
            << settings.height << "), median frame " << median(frame_ms) << " ms ("
            << renderer->timingMethod() << ")\n";
  if (!options.stats_json.empty()) {
    nlohmann::json report = {
        {"platform", context->platformName()},
        {"board", board.name},
        {"preset", preset_name},
        {"platform_detail", context->detail()},
        {"gl_renderer", caps.renderer},
        {"gl_version", caps.version},
        {"light_map_format",
         renderer->plan().light_map_size ? renderer->lightMapFormat().name : "none"},
        {"timing_method", renderer->timingMethod()},
        {"technique", techniqueName(settings.technique)},
        {"size", {settings.width, settings.height}},
        {"light_map_size", renderer->plan().light_map_size},
        {"blur_passes", renderer->plan().count(PassKind::kBlur)},
        {"poisson_taps", settings.poisson_taps},
        {"plan", renderer->plan().describe()},
        {"blur_fit_residual",
         [&] {
           const glm::dvec3 r = profileFitResidual(renderer->blurKernels());
           return std::vector<double>{r.r, r.g, r.b};
         }()},
        {"render_target_bytes", renderer->renderTargetBytes()},
        {"live_gl_objects", liveGlObjects()},
        {"frames", frames},
        {"median_frame_ms", median(frame_ms)},
        {"median_pass_ms", summary_passes},
    };
    std::ofstream out(options.stats_json);
    out << report.dump(2) << "\n";
    if (!out) throw BadOption("--stats-json " + options.stats_json + ": cannot write");
  }
  return 0;
}

}  // namespace

int runRender(const RenderOptions& options) {
  return reportFailures([&] { return renderCommand(options); });
}

}  // namespace skin
