// `render`'s frames: the camera the options ask for, the quality switch polled at each frame
// boundary, --orbit-speed stepped on the frame clock, and what every frame measured (the
// --stats-json report).
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/render_command.hpp"
#include "control/scripted_line_source.hpp"
#include "gl/capabilities.hpp"
#include "platform/gl_context.hpp"
#include "render/camera_rig.hpp"
#include "render/renderer.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {

class RenderFrames {
 public:
  // `setup` (its quality selection and settings follow the switch) and `frame_clock` (the
  // --gpio-script's clock) must outlive this.
  RenderFrames(const RenderOptions& options, const GlCapabilities& caps, Scene scene,
               ContextSetup* setup, SimulatedClock* frame_clock);

  // Renders options.frames frames; the last one's stages go to --dump-dir when it is given.
  void run();

  const Renderer& renderer() const { return *renderer_; }
  // Median GPU time of the frames after the first (shader compilation), or of the only one.
  double medianFrameMs() const;
  // The --stats-json report of the run.
  nlohmann::json statsReport(const GlContext& context) const;

 private:
  void placeCamera();
  void pollQualitySwitch(int frame);
  void stepOrbit(int frame);
  void renderFrame(int frame);

  const RenderOptions& options_;
  const GlCapabilities& caps_;
  Scene scene_;
  ContextSetup& setup_;
  SimulatedClock& frame_clock_;
  double frame_period_s_;  // of the board's frame rate
  std::unique_ptr<Renderer> renderer_;
  bool orbiting_ = false;  // the camera options replaced the scene's camera
  OrbitCamera orbit_;
  double start_orbit_deg_ = 0.0;
  nlohmann::json frames_ = nlohmann::json::array();
  std::vector<double> frame_ms_;
  std::map<std::string, std::vector<double>> pass_ms_;  // blur passes as "blur#k"
};

}  // namespace skin
