// skin::api::Renderer: the board, the preset and the internal renderer on the host's context,
// with the host's GL state saved around every frame (HostGlState).
#include <EGL/egl.h>

#include <chrono>
#include <utility>

#include "api/api_scene.hpp"
#include "api/error_mapping.hpp"
#include "gl/capabilities.hpp"
#include "gl/host_state.hpp"
#include "render/frame_plan.hpp"
#include "render/renderer.hpp"
#include "setup/settings_resolver.hpp"
#include "skin/skin.hpp"

namespace skin::api {
namespace {

void* eglProcAddress(const char* name) {
  return reinterpret_cast<void*>(eglGetProcAddress(name));
}

GLADapiproc loadThroughHost(void* userptr, const char* name) {
  auto lookup = reinterpret_cast<ProcAddressFunction>(userptr);
  return reinterpret_cast<GLADapiproc>(lookup(name));
}

// The module's own GLES loader (private to the library) filled from the host's lookup; the
// same checks as the headless platforms make.
void loadEntryPoints(ProcAddressFunction lookup) {
  const int version = gladLoadGLES2UserPtr(loadThroughHost, reinterpret_cast<void*>(lookup));
  if (version == 0 || glad_glGetString == nullptr || glad_glGetString(GL_VERSION) == nullptr) {
    throw Error(Error::Kind::kUnsupported,
                "skin-es: no current GL context, or it exposes no GL entry points");
  }
  if (GLAD_VERSION_MAJOR(version) < 3 || glad_glGenVertexArrays == nullptr) {
    throw Error(Error::Kind::kUnsupported,
                "skin-es: the current context is GL " +
                    std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
                    std::to_string(GLAD_VERSION_MINOR(version)) +
                    ", below the GLES 3.0 feature level the module needs");
  }
}

skin::Camera toInternal(const api::Camera& c) {
  skin::Camera camera;
  camera.position = {c.position[0], c.position[1], c.position[2]};
  camera.target = {c.target[0], c.target[1], c.target[2]};
  camera.up = {c.up[0], c.up[1], c.up[2]};
  camera.vertical_fov_deg = c.vertical_fov_deg;
  camera.near_m = c.near_m;
  camera.far_m = c.far_m;
  return camera;
}

// A GL error the host left pending would be blamed on the module's first pass: report it as
// the host's, before anything is drawn.
void refusePendingHostError() {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  throw Error(Error::Kind::kGl, std::string("skin-es: the host left ") + glErrorName(error) +
                                    " pending before render(); cleared");
}

// Restores the host's state when the frame ends, by return or by throw.
class HostStateScope {
 public:
  HostStateScope() : saved_(HostGlState::capture()) { HostGlState::resetToDefaults(); }
  ~HostStateScope() {
    saved_.restore();
    while (glGetError() != GL_NO_ERROR) {  // a failed frame's leftovers are not the host's
    }
  }
  HostStateScope(const HostStateScope&) = delete;
  HostStateScope& operator=(const HostStateScope&) = delete;

 private:
  HostGlState saved_;
};

}  // namespace

struct Renderer::Impl {
  std::shared_ptr<const Scene::Data> scene;
  skin::BoardConfig board;  // fitted to the context
  GlCapabilities caps;
  std::string preset;
  std::vector<std::string> warnings;
  std::unique_ptr<skin::Renderer> renderer;  // built for `width` x `height` and `preset`
  int width = 0;
  int height = 0;
  bool stale = true;                   // preset changed since `renderer` was built
  std::optional<skin::Camera> camera;  // the last one given
  int frames = 0;
  FrameStats last;

  void rebuild(int new_width, int new_height) {
    SettingsOverrides overrides;
    overrides.size = ImageSize{new_width, new_height};
    RenderSettings settings = resolveRenderSettings(board, preset, overrides);
    checkSettingsFitContext(settings, caps);
    for (std::string& w : fitSettingsToContext(&settings, caps)) warnings.push_back(std::move(w));
    renderer.reset();  // its GL objects go before the new ones are made
    renderer = std::make_unique<skin::Renderer>(caps, scene->scene, settings);
    for (const std::string& w : renderer->warnings()) warnings.push_back(w);
    if (camera) renderer->setCamera(*camera);
    width = new_width;
    height = new_height;
    stale = false;
  }
};

Renderer::Renderer(const Scene& scene, const RendererOptions& options)
    : impl_(std::make_unique<Impl>()) {
  translateErrors("skin-es: renderer", [&] {
    // The board and preset first: a bad name is the caller's input, whatever the context.
    impl_->board = loadBoard(options.board, QualityRequest{options.preset, ""});
    impl_->preset = options.preset.empty() ? impl_->board.default_preset : options.preset;
    ProcAddressFunction lookup =
        options.get_proc_address ? options.get_proc_address : eglProcAddress;
    loadEntryPoints(lookup);
    refusePendingHostError();
    HostStateScope host_state;
    impl_->caps = detectCapabilities([lookup](const char* name) { return lookup(name); });
    impl_->warnings = fitBoardToContext(&impl_->board, impl_->caps);
    impl_->scene = scene.data_;
  });
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const FrameStats& Renderer::render(const FrameTarget& target, const std::optional<Camera>& camera) {
  return translateErrors("skin-es: frame", [&]() -> const FrameStats& {
    if (target.width <= 0 || target.height <= 0 || target.width > 16384 || target.height > 16384) {
      throw Error(Error::Kind::kBadInput,
                  "skin-es: render(): the rectangle is " + std::to_string(target.width) + "x" +
                      std::to_string(target.height) + "; each side must be 1..16384");
    }
    refusePendingHostError();
    HostStateScope host_state;
    Impl& m = *impl_;
    if (camera) m.camera = toInternal(*camera);
    if (m.stale || m.width != target.width || m.height != target.height) {
      m.rebuild(target.width, target.height);
    } else if (camera) {
      m.renderer->setCamera(*m.camera);
    }
    const auto start = std::chrono::steady_clock::now();
    const skin::FrameStats stats = m.renderer->renderFrame();
    m.renderer->blitFinalImage(target.framebuffer, target.x, target.y, target.width, target.height);
    // Filled in place: the pass list and its names reuse their buffers from frame to frame.
    FrameStats& out = m.last;
    out.frame = m.frames++;
    out.gpu_ms = stats.gpu_ms;
    out.cpu_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    out.preset = m.preset;
    out.lod = lodName(stats.lod);
    out.light_map_reused = stats.light_map_reused;
    out.frustum_culled = stats.frustum_culled;
    out.passes.resize(stats.passes.size());
    for (std::size_t i = 0; i < stats.passes.size(); ++i) {
      out.passes[i].pass = stats.passes[i].pass;
      out.passes[i].ms = stats.passes[i].ms;
    }
    return out;
  });
}

void Renderer::setPreset(const std::string& preset) {
  translateErrors("skin-es: setPreset", [&] {
    impl_->board.preset(preset);  // throws naming the board's presets
    if (preset == impl_->preset) return;
    impl_->preset = preset;
    impl_->stale = true;  // rebuilt by the next frame, with the context current
  });
}

const std::string& Renderer::preset() const {
  return impl_->preset;
}

std::vector<std::string> Renderer::presets() const {
  std::vector<std::string> names;
  for (const auto& p : impl_->board.presets) names.push_back(p.name);
  return names;
}

const FrameStats& Renderer::lastFrame() const {
  return impl_->last;
}

std::string Renderer::glRenderer() const {
  return impl_->caps.renderer + " (" + impl_->caps.version + ")";
}

const std::vector<std::string>& Renderer::warnings() const {
  return impl_->warnings;
}

std::vector<std::uint8_t> Renderer::lastImageRgba8() const {
  return translateErrors("skin-es: lastImageRgba8", [&] {
    if (!impl_->renderer) return std::vector<std::uint8_t>{};
    HostStateScope host_state;
    return impl_->renderer->finalImageRgba8();
  });
}

}  // namespace skin::api
