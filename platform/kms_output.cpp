// EGL on GBM with legacy DRM/KMS mode setting, after kmscube's common.c + drm-legacy.c: the
// card, connector, mode and CRTC from kms_card (waiting for a display, DRM master), a GBM
// surface the EGL window, and each swapped front buffer shown by kms_scanout (drmModeSetCrtc
// first, then page flips paced in whole vblanks, unplug and replug).
#include "platform/kms_output.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <gbm.h>
#include <glad/gles2.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>

#include "platform/drm_api.hpp"
#include "platform/egl_errors.hpp"
#include "platform/kms_scanout.hpp"
#include "platform/systemd_notify.hpp"

namespace skin {
namespace {

bool hasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t length = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += length) {
    if ((p == list || p[-1] == ' ') && (p[length] == ' ' || p[length] == '\0')) return true;
  }
  return false;
}

std::string eglFailed(const char* call) {
  return std::string(call) + " failed: " + eglErrorName(eglGetError());
}
std::string errnoFailed(const std::string& call) {
  return call + " failed: " + std::strerror(errno);
}

// The DRM framebuffer of a GBM buffer object, created once (with the buffer's modifier) and
// removed with the bo (kmscube's drm_fb_get_from_bo).
struct BoFramebuffer {
  DrmApi* api;
  int fd;
  uint32_t fb_id;
};

void destroyBoFramebuffer(gbm_bo*, void* data) {
  auto* fb = static_cast<BoFramebuffer*>(data);
  if (fb->fb_id) fb->api->removeFramebuffer(fb->fd, fb->fb_id);
  delete fb;
}

uint32_t framebufferOf(DrmApi& api, int fd, gbm_bo* bo) {
  if (auto* fb = static_cast<BoFramebuffer*>(gbm_bo_get_user_data(bo))) return fb->fb_id;
  const uint32_t fb_id = createFramebuffer(api, fd, describeGbmBuffer(bo));
  gbm_bo_set_user_data(bo, new BoFramebuffer{&api, fd, fb_id}, destroyBoFramebuffer);
  return fb_id;
}

class GbmKmsOutput final : public KmsOutput {
 public:
  explicit GbmKmsOutput(std::unique_ptr<DrmApi> api) : api_(std::move(api)) {}
  ~GbmKmsOutput() override { release(); }

  const char* platformName() const override { return "kms"; }
  std::string detail() const override { return detail_; }
  void* procAddress(const char* name) const override {
    return reinterpret_cast<void*>(eglGetProcAddress(name));
  }
  int width() const override { return card_.output.mode.width; }
  int height() const override { return card_.output.mode.height; }
  int refreshHz() const override { return scanout_->mode().refresh_hz; }
  void setTargetFps(double fps) override { scanout_->setTargetFps(fps); }
  double lastPresentWaitMs() const override { return scanout_->lastPresentWaitMs(); }
  double lastPresentIntervalMs() const override { return scanout_->lastPresentIntervalMs(); }

  bool present() override {
    if (!eglSwapBuffers(display_, surface_)) throw PlatformError(eglFailed("eglSwapBuffers"));
    gbm_bo* next = gbm_surface_lock_front_buffer(gbm_surface_);
    if (next == nullptr) throw PlatformError(errnoFailed("gbm_surface_lock_front_buffer"));
    bool shown = false;
    try {
      shown = scanout_->show(framebufferOf(*api_, card_.fd, next));
    } catch (...) {
      gbm_surface_release_buffer(gbm_surface_, next);
      throw;
    }
    if (!shown) {  // unplugged: the buffer goes back at once, so the surface never runs dry
      gbm_surface_release_buffer(gbm_surface_, next);
      return false;
    }
    if (front_bo_) gbm_surface_release_buffer(gbm_surface_, front_bo_);
    front_bo_ = next;
    return true;
  }

  // Builds everything or throws; the destructor undoes what was built.
  void open(const KmsOutputSpec& spec, std::vector<std::string>* attempts,
            const std::function<void(const std::string&)>& log) {
    const auto record = [attempts](const std::string& line) { attempts->push_back(line); };
    card_ = waitForKmsCard(*api_, spec, record, log, [] {
      // Ready while waiting: the unit's start must not time out on a TV that is still off.
      systemdNotifyReady("waiting for a display");
      systemdNotifyWatchdog();
    });
    acquireDrmMaster(*api_, &card_);
    scanout_ = std::make_unique<KmsScanout>(*api_, card_, log);
    createEgl(attempts);
  }

 private:
  void createEgl(std::vector<std::string>* attempts) {
    gbm_ = gbm_create_device(card_.fd);
    if (gbm_ == nullptr) {
      throw PlatformError(errnoFailed("gbm_create_device(" + card_.path + ")"));
    }
    gbm_surface_ = gbm_surface_create(gbm_, width(), height(), GBM_FORMAT_XRGB8888,
                                      GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING);
    if (gbm_surface_ == nullptr) throw PlatformError(errnoFailed("gbm_surface_create(XRGB8888)"));

    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(client, "EGL_KHR_platform_gbm") &&
        !hasExtension(client, "EGL_MESA_platform_gbm")) {
      throw PlatformError(
          "EGL client offers neither EGL_KHR_platform_gbm nor EGL_MESA_platform_gbm");
    }
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display == nullptr) {
      throw PlatformError("eglGetProcAddress(eglGetPlatformDisplayEXT) returned null");
    }
    display_ = get_platform_display(EGL_PLATFORM_GBM_KHR, gbm_, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw PlatformError(eglFailed("eglGetPlatformDisplay(GBM)"));
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw PlatformError(eglFailed("eglInitialize"));
    initialized_ = true;
    if (!eglBindAPI(EGL_OPENGL_ES_API)) throw PlatformError(eglFailed("eglBindAPI"));

    // The config whose native visual is the GBM surface's format (kmscube's
    // match_config_to_visual).
    const EGLint attributes[] = {EGL_SURFACE_TYPE,
                                 EGL_WINDOW_BIT,
                                 EGL_RED_SIZE,
                                 8,
                                 EGL_GREEN_SIZE,
                                 8,
                                 EGL_BLUE_SIZE,
                                 8,
                                 EGL_RENDERABLE_TYPE,
                                 EGL_OPENGL_ES3_BIT,
                                 EGL_NONE};
    EGLint count = 0;
    if (!eglChooseConfig(display_, attributes, nullptr, 0, &count) || count == 0) {
      throw PlatformError("eglChooseConfig found no GLES 3 window config (" +
                          std::string(eglErrorName(eglGetError())) + ")");
    }
    std::vector<EGLConfig> configs(static_cast<std::size_t>(count));
    eglChooseConfig(display_, attributes, configs.data(), count, &count);
    EGLConfig config = nullptr;
    for (EGLConfig c : configs) {
      EGLint visual = 0;
      if (eglGetConfigAttrib(display_, c, EGL_NATIVE_VISUAL_ID, &visual) &&
          static_cast<uint32_t>(visual) == GBM_FORMAT_XRGB8888) {
        config = c;
        break;
      }
    }
    if (config == nullptr) throw PlatformError("no EGL config matches GBM_FORMAT_XRGB8888");

    // Ask for reset notification so a GPU reset reads as GL_*_CONTEXT_RESET instead of hanging;
    // drivers without EGL_EXT_create_context_robustness get a plain context.
    const char* display_extensions = eglQueryString(display_, EGL_EXTENSIONS);
    const bool robust = hasExtension(display_extensions, "EGL_EXT_create_context_robustness");
    const EGLint robust_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3,
                                        EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY_EXT,
                                        EGL_LOSE_CONTEXT_ON_RESET_EXT, EGL_NONE};
    const EGLint plain_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_NONE};
    std::string how = "plain context";
    if (robust) {
      context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, robust_attributes);
      how = "lose-context-on-reset";
      if (context_ == EGL_NO_CONTEXT) {
        how =
            std::string("plain context (reset notification: ") + eglErrorName(eglGetError()) + ")";
      }
    }
    if (context_ == EGL_NO_CONTEXT) {
      context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, plain_attributes);
    }
    if (context_ == EGL_NO_CONTEXT) throw PlatformError(eglFailed("eglCreateContext(GLES 3)"));
    surface_ = eglCreateWindowSurface(display_, config,
                                      reinterpret_cast<EGLNativeWindowType>(gbm_surface_), nullptr);
    if (surface_ == EGL_NO_SURFACE) throw PlatformError(eglFailed("eglCreateWindowSurface(GBM)"));
    if (!eglMakeCurrent(display_, surface_, surface_, context_)) {
      throw PlatformError(eglFailed("eglMakeCurrent(GBM window)"));
    }
    const int version = gladLoadGLES2UserPtr(
        [](void* self, const char* name) {
          return reinterpret_cast<GLADapiproc>(static_cast<GbmKmsOutput*>(self)->procAddress(name));
        },
        this);
    if (version == 0 || GLAD_VERSION_MAJOR(version) < 3) {
      throw PlatformError("kms: gladLoadGLES2 found no GLES 3 entry points on the GBM context");
    }
    detail_ = "EGL_PLATFORM_GBM_KHR on " + card_.path + " (" + card_.driver + "), " +
              card_.output.name + " " + std::to_string(width()) + "x" + std::to_string(height()) +
              "@" + std::to_string(refreshHz()) + " Hz, EGL " + std::to_string(major) + "." +
              std::to_string(minor) + ", " + how;
    attempts->push_back("kms: " + detail_);
  }

  void release() {
    if (display_ != EGL_NO_DISPLAY) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    scanout_.reset();  // restores what the CRTC showed, so the console comes back
    if (front_bo_ != nullptr) gbm_surface_release_buffer(gbm_surface_, front_bo_);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    if (initialized_) eglTerminate(display_);
    eglReleaseThread();
    if (gbm_surface_ != nullptr) gbm_surface_destroy(gbm_surface_);  // removes the bos' FBs
    if (gbm_ != nullptr) gbm_device_destroy(gbm_);
    if (card_.fd >= 0) api_->close(card_.fd);
  }

  std::unique_ptr<DrmApi> api_;  // first: the bos' destroy callbacks use it
  KmsCard card_;
  std::unique_ptr<KmsScanout> scanout_;
  gbm_device* gbm_ = nullptr;
  gbm_surface* gbm_surface_ = nullptr;
  gbm_bo* front_bo_ = nullptr;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  bool initialized_ = false;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
  std::string detail_;
};

}  // namespace

bool kmsAvailable() {
  return true;
}

std::unique_ptr<KmsOutput> createKmsOutput(const KmsOutputSpec& spec,
                                           std::vector<std::string>* attempts,
                                           const std::function<void(const std::string&)>& log) {
  const std::function<void(const std::string&)> say = log ? log : [](const std::string& line) {
    std::cerr << line << "\n" << std::flush;
  };
  auto output = std::make_unique<GbmKmsOutput>(createSystemDrmApi());
  output->open(spec, attempts, say);  // a throw destroys what was built
  return output;
}

}  // namespace skin
