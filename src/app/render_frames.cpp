#include "app/render_frames.hpp"

#include <algorithm>
#include <iostream>
#include <optional>

#include "app/stage_files.hpp"
#include "gl/objects.hpp"
#include "passes/blur_kernel.hpp"
#include "platform/gpio/line_source.hpp"
#include "scene/gltf_loader.hpp"

namespace skin {
namespace {

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

nlohmann::json techniqueCountsJson(const TechniqueCounts& counts) {
  return {{techniqueName(Technique::kTextureSpace), counts.texture_space},
          {techniqueName(Technique::kPreintegrated), counts.preintegrated},
          {techniqueName(Technique::kPlain), counts.plain}};
}

// Which technique drew each object (skin without UVs is pre-integrated under texture-space).
nlohmann::json objectTechniquesJson(const std::vector<ObjectTechnique>& techniques) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectTechnique& t : techniques) {
    objects.push_back({{"object", t.object},
                       {"name", t.name},
                       {"role", toString(t.role)},
                       {"technique", techniqueName(t.technique)}});
  }
  return objects;
}

}  // namespace

RenderFrames::RenderFrames(const RenderOptions& options, const GlCapabilities& caps, Scene scene,
                           ContextSetup* setup, SimulatedClock* frame_clock)
    : options_(options),
      caps_(caps),
      scene_(std::move(scene)),
      setup_(*setup),
      frame_clock_(*frame_clock),
      frame_period_s_(1.0 / frameRateHzOf(setup->board)) {
  renderer_ = std::make_unique<Renderer>(caps_, scene_, setup_.settings);
  placeCamera();
  for (const auto& w : renderer_->warnings()) std::cerr << "skinrender: warning: " << w << "\n";
  const TechniqueCounts& techniques = renderer_->techniqueCounts();
  std::cerr << "skinrender: light map "
            << (renderer_->plan().light_map_size > 0 ? renderer_->lightMapFormat().name : "none")
            << ", final image " << renderer_->msaaSamples() << "x MSAA, objects "
            << techniques.texture_space << " texture-space, " << techniques.preintegrated
            << " preintegrated, " << techniques.plain << " plain, plan "
            << renderer_->plan().describe() << "\n";
}

// Camera options orbit the head's centre; without them the scene's camera stays.
void RenderFrames::placeCamera() {
  const RenderOptions& o = options_;
  orbiting_ = o.camera_distance_m || o.camera_orbit_deg || o.camera_elevation_deg ||
              o.camera_look_away || o.orbit_speed_deg_s != 0.0;
  orbit_ = orbitOf(scene_.camera, renderer_->headCenter());
  if (o.camera_distance_m) orbit_.distance_m = *o.camera_distance_m;
  if (o.camera_orbit_deg) orbit_.orbit_deg = *o.camera_orbit_deg;
  if (o.camera_elevation_deg) orbit_.elevation_deg = *o.camera_elevation_deg;
  orbit_.look_away = o.camera_look_away;
  start_orbit_deg_ = orbit_.orbit_deg;
  if (orbiting_) {
    scene_.camera = orbitCameraAround(renderer_->headCenter(), renderer_->headRadius(), orbit_);
    renderer_->setCamera(scene_.camera);
  }
}

void RenderFrames::run() {
  for (int f = 0; f < options_.frames; ++f) {
    pollQualitySwitch(f);
    stepOrbit(f);
    renderFrame(f);
  }
}

// A switch change takes effect at the frame boundary: the next frame is whole in the new
// preset, and the old preset's targets are released before the new ones exist.
void RenderFrames::pollQualitySwitch(int frame) {
  frame_clock_.setMs(frame * frame_period_s_ * 1000.0);
  if (auto change = setup_.quality.pollPresetChange()) {
    setup_.settings = resolveRenderSettings(setup_.board, *change, options_.setup.overrides);
    for (const auto& w : fitSettingsToContext(&setup_.settings, caps_)) {
      std::cerr << "skinrender: warning: " << w << "\n";
    }
    renderer_.reset();
    renderer_ = std::make_unique<Renderer>(caps_, scene_, setup_.settings);
    renderer_->setCamera(scene_.camera);
    std::cerr << "skinrender: frame " << frame << ": quality switch selects preset " << *change
              << " (" << renderer_->plan().describe() << ")\n";
  }
  for (const auto& w : setup_.quality.takeWarnings()) {
    std::cerr << "skinrender: warning: " << w << "\n";
  }
}

// --orbit-speed is in degrees per second, as in the kiosk: frame n is n frame periods in.
void RenderFrames::stepOrbit(int frame) {
  if (options_.orbit_speed_deg_s == 0.0 || frame == 0) return;
  orbit_.orbit_deg = start_orbit_deg_ + options_.orbit_speed_deg_s * frame * frame_period_s_;
  scene_.camera = orbitCameraAround(renderer_->headCenter(), renderer_->headRadius(), orbit_);
  renderer_->setCamera(scene_.camera);
}

void RenderFrames::renderFrame(int frame) {
  // --dump-dir: the stages of the last frame only.
  std::optional<StageFiles> stage_files;
  if (frame + 1 == options_.frames && !options_.dump_dir.empty()) {
    stage_files.emplace(options_.dump_dir);
  }
  const FrameStats stats = renderer_->renderFrame(stage_files ? &*stage_files : nullptr);
  nlohmann::json passes = nlohmann::json::array();
  std::map<std::string, int> seen;
  for (const PassTiming& p : stats.passes) {
    passes.push_back({{"name", p.pass}, {"ms", p.ms}});
    const int k = seen[p.pass]++;
    pass_ms_[p.pass + (p.pass == "blur" ? "#" + std::to_string(k) : "")].push_back(p.ms);
  }
  nlohmann::json record = {{"frame", frame},
                           {"preset", setup_.quality.preset()},
                           {"light_map_size", renderer_->plan().light_map_size},
                           {"render_target_bytes", renderer_->renderTargetBytes()},
                           {"lod", lodName(stats.lod)},
                           {"lightmap_reused", stats.light_map_reused},
                           {"frustum_culled", stats.frustum_culled},
                           {"texel_fraction", stats.texel_fraction},
                           {"technique_counts", techniqueCountsJson(stats.techniques)},
                           {"equivalent_distance_m", stats.equivalent_distance_m},
                           {"passes", passes},
                           {"gpu_ms", stats.gpu_ms},
                           {"cpu_ms", stats.cpu_ms}};
  if (orbiting_) record["camera_orbit_deg"] = orbit_.orbit_deg;
  frames_.push_back(std::move(record));
  // The first frame includes shader compilation and first-use costs (as kmscube/glmark2
  // do, it is left out of the medians when there are more frames).
  if (frame > 0 || options_.frames == 1) frame_ms_.push_back(stats.gpu_ms);
}

double RenderFrames::medianFrameMs() const {
  return median(frame_ms_);
}

nlohmann::json RenderFrames::statsReport(const GlContext& context) const {
  nlohmann::json summary_passes = nlohmann::json::object();
  for (auto [name, values] : pass_ms_) {
    if (values.size() > 1) values.erase(values.begin());
    summary_passes[name] = median(values);
  }
  const Renderer& r = *renderer_;
  const RenderSettings& settings = setup_.settings;
  const glm::dvec3 residual = profileFitResidual(r.blurKernels());
  return {
      {"platform", context.platformName()},
      {"board", setup_.board.name},
      {"preset", setup_.quality.preset()},
      {"gpio_backend", gpioBackendName()},
      {"platform_detail", context.detail()},
      {"gl_renderer", caps_.renderer},
      {"gl_version", caps_.version},
      {"light_map_format", r.plan().light_map_size ? r.lightMapFormat().name : "none"},
      {"msaa_samples", r.msaaSamples()},
      // Light-map texels the blur works on (charts + dilation ring); null without a blur.
      {"chart_fill", r.chartFill() ? nlohmann::json(*r.chartFill()) : nlohmann::json(nullptr)},
      {"timing_method", r.timingMethod()},
      {"technique", techniqueName(settings.technique)},
      {"objects", objectTechniquesJson(r.objectTechniques())},
      {"technique_counts", techniqueCountsJson(r.techniqueCounts())},
      {"size", {settings.width, settings.height}},
      {"light_map_size", r.plan().light_map_size},
      {"blur_passes", r.plan().count(PassKind::kBlur)},
      {"poisson_taps", settings.poisson_taps},
      {"plan", r.plan().describe()},
      {"blur_fit_residual", std::vector<double>{residual.r, residual.g, residual.b}},
      {"render_target_bytes", r.renderTargetBytes()},
      {"live_gl_objects", liveGlObjects()},
      {"frames", frames_},
      {"median_frame_ms", medianFrameMs()},
      {"median_pass_ms", summary_passes},
  };
}

}  // namespace skin
