// EGL on GBM with legacy DRM/KMS mode setting, after kmscube's common.c + drm-legacy.c:
// open /dev/dri/cardN, pick a connector and mode, find a CRTC, make a GBM surface the EGL window,
// and show each swapped front buffer with drmModeSetCrtc (first frame) / drmModePageFlip (then),
// waiting for the flip event so the frame rate follows vsync.
#include "platform/kms_output.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dirent.h>
#include <fcntl.h>
#include <gbm.h>
#include <glad/gles2.h>
#include <sys/select.h>
#include <unistd.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <sys/stat.h>
#include <cerrno>
#include <cstring>
#include <string>

#include "platform/egl_errors.hpp"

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

std::string connectorName(const drmModeConnector* c) {
  const char* type = drmModeGetConnectorTypeName(c->connector_type);
  return std::string(type ? type : "Unknown") + "-" + std::to_string(c->connector_type_id);
}

// The DRM framebuffer of a GBM buffer object, created once and freed with the bo (kmscube's
// drm_fb_get_from_bo).
struct BoFramebuffer {
  int fd;
  uint32_t fb_id;
};

void destroyBoFramebuffer(gbm_bo*, void* data) {
  auto* fb = static_cast<BoFramebuffer*>(data);
  if (fb->fb_id) drmModeRmFB(fb->fd, fb->fb_id);
  delete fb;
}

uint32_t framebufferOf(int fd, gbm_bo* bo) {
  if (auto* fb = static_cast<BoFramebuffer*>(gbm_bo_get_user_data(bo))) return fb->fb_id;
  const uint32_t width = gbm_bo_get_width(bo), height = gbm_bo_get_height(bo);
  uint32_t handles[4] = {gbm_bo_get_handle(bo).u32, 0, 0, 0};
  uint32_t strides[4] = {gbm_bo_get_stride(bo), 0, 0, 0};
  uint32_t offsets[4] = {0, 0, 0, 0};
  uint32_t fb_id = 0;
  if (drmModeAddFB2(fd, width, height, gbm_bo_get_format(bo), handles, strides, offsets, &fb_id,
                    0) != 0) {
    // Older drivers: the legacy call with depth 24, 32 bpp (XRGB8888).
    if (drmModeAddFB(fd, width, height, 24, 32, strides[0], handles[0], &fb_id) != 0) {
      throw PlatformError(errnoFailed("drmModeAddFB2/drmModeAddFB"));
    }
  }
  gbm_bo_set_user_data(bo, new BoFramebuffer{fd, fb_id}, destroyBoFramebuffer);
  return fb_id;
}

void pageFlipHandler(int, unsigned, unsigned, unsigned, void* data) {
  *static_cast<bool*>(data) = false;
}

class GbmKmsOutput final : public KmsOutput {
 public:
  ~GbmKmsOutput() override { release(); }

  const char* platformName() const override { return "kms"; }
  std::string detail() const override { return detail_; }
  void* procAddress(const char* name) const override {
    return reinterpret_cast<void*>(eglGetProcAddress(name));
  }
  int width() const override { return static_cast<int>(mode_.hdisplay); }
  int height() const override { return static_cast<int>(mode_.vdisplay); }

  void present() override {
    if (!eglSwapBuffers(display_, surface_)) throw PlatformError(eglFailed("eglSwapBuffers"));
    gbm_bo* next = gbm_surface_lock_front_buffer(gbm_surface_);
    if (next == nullptr) throw PlatformError(errnoFailed("gbm_surface_lock_front_buffer"));
    const uint32_t fb = framebufferOf(fd_, next);
    if (!mode_set_) {
      if (drmModeSetCrtc(fd_, crtc_id_, fb, 0, 0, &connector_id_, 1, &mode_) != 0) {
        gbm_surface_release_buffer(gbm_surface_, next);
        throw PlatformError(errnoFailed("drmModeSetCrtc(" + connector_ + ")"));
      }
      mode_set_ = true;
    } else {
      bool waiting = true;
      if (drmModePageFlip(fd_, crtc_id_, fb, DRM_MODE_PAGE_FLIP_EVENT, &waiting) != 0) {
        gbm_surface_release_buffer(gbm_surface_, next);
        throw PlatformError(errnoFailed("drmModePageFlip(" + connector_ + ")"));
      }
      drmEventContext events{};
      events.version = 2;
      events.page_flip_handler = pageFlipHandler;
      while (waiting) {
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(fd_, &fds);
        timeval timeout{1, 0};  // a flip takes one refresh; a second means the display is gone
        const int ready = select(fd_ + 1, &fds, nullptr, nullptr, &timeout);
        if (ready < 0 && errno == EINTR) continue;  // a signal: the flip still completes
        if (ready <= 0) {
          throw PlatformError(ready == 0 ? "drmModePageFlip: no flip event within 1 s"
                                         : errnoFailed("select(DRM fd)"));
        }
        drmHandleEvent(fd_, &events);
      }
    }
    if (front_bo_) gbm_surface_release_buffer(gbm_surface_, front_bo_);
    front_bo_ = next;
  }

  // Builds everything or throws; the destructor undoes what was built.
  void open(const KmsOutputSpec& spec, std::vector<std::string>* attempts) {
    openDevice(spec, attempts);
    pickConnectorAndMode(spec, attempts);
    createEgl(attempts);
  }

 private:
  void openDevice(const KmsOutputSpec& spec, std::vector<std::string>* attempts) {
    std::vector<std::string> candidates;
    if (!spec.device.empty()) {
      candidates.push_back(spec.device);
    } else {
      struct stat info {};
      if (stat("/dev/dri", &info) != 0) {
        throw KmsUnavailableError(
            "--output kms: no /dev/dri on this machine (no DRM/KMS driver loaded, or the "
            "container does not pass the device through); use --output headless");
      }
      for (int i = 0; i < 16; ++i) candidates.push_back("/dev/dri/card" + std::to_string(i));
    }
    for (const std::string& path : candidates) {
      const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
      if (fd < 0) {
        if (errno != ENOENT || !spec.device.empty())
          attempts->push_back(errnoFailed("kms: open " + path));
        continue;
      }
      drmModeRes* resources = drmModeGetResources(fd);
      if (resources == nullptr) {
        attempts->push_back("kms: " + path + ": drmModeGetResources failed (not a KMS device)");
        ::close(fd);
        continue;
      }
      fd_ = fd;
      resources_ = resources;
      device_ = path;
      attempts->push_back("kms: " + path + ": " + std::to_string(resources->count_connectors) +
                          " connector(s), " + std::to_string(resources->count_crtcs) + " CRTC(s)");
      return;
    }
    throw KmsUnavailableError("--output kms: no KMS-capable /dev/dri/card* device could be opened");
  }

  void pickConnectorAndMode(const KmsOutputSpec& spec, std::vector<std::string>* attempts) {
    drmModeConnector* chosen = nullptr;
    std::string seen;
    for (int i = 0; i < resources_->count_connectors && !chosen; ++i) {
      drmModeConnector* c = drmModeGetConnector(fd_, resources_->connectors[i]);
      if (c == nullptr) continue;
      const std::string name = connectorName(c);
      const bool connected = c->connection == DRM_MODE_CONNECTED && c->count_modes > 0;
      seen += (seen.empty() ? "" : ", ") + name + (connected ? " (connected)" : "");
      if (connected && (spec.connector.empty() || spec.connector == name)) {
        chosen = c;
      } else {
        drmModeFreeConnector(c);
      }
    }
    if (chosen == nullptr) {
      throw KmsUnavailableError(
          "--output kms" + (spec.connector.empty() ? "" : ":" + spec.connector) + ": " + device_ +
          " has no " +
          (spec.connector.empty() ? "connected connector" : "connected connector of that name") +
          " (connectors: " + (seen.empty() ? "none" : seen) + ")");
    }
    connector_ = connectorName(chosen);
    connector_id_ = chosen->connector_id;
    // The requested size (preferring the mode flagged preferred at that size), else the
    // preferred mode, else the largest.
    int best = -1;
    for (int i = 0; i < chosen->count_modes; ++i) {
      const drmModeModeInfo& m = chosen->modes[i];
      if (spec.width > 0 && (m.hdisplay != spec.width || m.vdisplay != spec.height)) continue;
      const bool preferred = m.type & DRM_MODE_TYPE_PREFERRED;
      if (best < 0 || (preferred && !(chosen->modes[best].type & DRM_MODE_TYPE_PREFERRED)) ||
          (spec.width == 0 && !(chosen->modes[best].type & DRM_MODE_TYPE_PREFERRED) &&
           m.hdisplay * m.vdisplay > chosen->modes[best].hdisplay * chosen->modes[best].vdisplay)) {
        best = i;
      }
    }
    if (best < 0) {
      std::string modes;
      for (int i = 0; i < chosen->count_modes; ++i) {
        modes += (i ? ", " : "") + std::to_string(chosen->modes[i].hdisplay) + "x" +
                 std::to_string(chosen->modes[i].vdisplay);
      }
      drmModeFreeConnector(chosen);
      throw PlatformError("--output kms:" + connector_ + "@" + std::to_string(spec.width) + "x" +
                          std::to_string(spec.height) + ": no such mode (modes: " + modes + ")");
    }
    mode_ = chosen->modes[best];
    // The CRTC: the one the connector's encoder drives now, else any the encoders can reach.
    crtc_id_ = 0;
    if (drmModeEncoder* e =
            chosen->encoder_id ? drmModeGetEncoder(fd_, chosen->encoder_id) : nullptr) {
      crtc_id_ = e->crtc_id;
      drmModeFreeEncoder(e);
    }
    for (int i = 0; i < chosen->count_encoders && crtc_id_ == 0; ++i) {
      drmModeEncoder* e = drmModeGetEncoder(fd_, chosen->encoders[i]);
      if (e == nullptr) continue;
      for (int c = 0; c < resources_->count_crtcs; ++c) {
        if (e->possible_crtcs & (1u << c)) {
          crtc_id_ = resources_->crtcs[c];
          break;
        }
      }
      drmModeFreeEncoder(e);
    }
    drmModeFreeConnector(chosen);
    if (crtc_id_ == 0) throw PlatformError("--output kms:" + connector_ + ": no CRTC can drive it");
    saved_crtc_ = drmModeGetCrtc(fd_, crtc_id_);  // restored on exit, so the console comes back
    attempts->push_back("kms: connector " + connector_ + ", mode " + std::to_string(width()) + "x" +
                        std::to_string(height()) + "@" + std::to_string(mode_.vrefresh) +
                        " Hz, CRTC " + std::to_string(crtc_id_));
  }

  void createEgl(std::vector<std::string>* attempts) {
    gbm_ = gbm_create_device(fd_);
    if (gbm_ == nullptr) throw PlatformError(errnoFailed("gbm_create_device(" + device_ + ")"));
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
    detail_ = "EGL_PLATFORM_GBM_KHR on " + device_ + ", " + connector_ + " " +
              std::to_string(width()) + "x" + std::to_string(height()) + "@" +
              std::to_string(mode_.vrefresh) + " Hz, EGL " + std::to_string(major) + "." +
              std::to_string(minor) + ", " + how;
    attempts->push_back("kms: " + detail_);
  }

  void release() {
    if (display_ != EGL_NO_DISPLAY) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    if (saved_crtc_ != nullptr) {
      if (mode_set_) {
        drmModeSetCrtc(fd_, saved_crtc_->crtc_id, saved_crtc_->buffer_id, saved_crtc_->x,
                       saved_crtc_->y, &connector_id_, 1, &saved_crtc_->mode);
      }
      drmModeFreeCrtc(saved_crtc_);
    }
    if (front_bo_ != nullptr) gbm_surface_release_buffer(gbm_surface_, front_bo_);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    if (initialized_) eglTerminate(display_);
    eglReleaseThread();
    if (gbm_surface_ != nullptr) gbm_surface_destroy(gbm_surface_);
    if (gbm_ != nullptr) gbm_device_destroy(gbm_);
    if (resources_ != nullptr) drmModeFreeResources(resources_);
    if (fd_ >= 0) ::close(fd_);
  }

  int fd_ = -1;
  std::string device_;
  drmModeRes* resources_ = nullptr;
  std::string connector_;
  uint32_t connector_id_ = 0;
  uint32_t crtc_id_ = 0;
  drmModeModeInfo mode_{};
  drmModeCrtc* saved_crtc_ = nullptr;
  bool mode_set_ = false;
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
                                           std::vector<std::string>* attempts) {
  auto output = std::make_unique<GbmKmsOutput>();
  output->open(spec, attempts);  // a throw destroys what was built
  return output;
}

}  // namespace skin
