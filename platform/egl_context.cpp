// Headless EGL, in the order that works on the most machines (as Filament's PlatformEGL does):
//   1. EGL_MESA_platform_surfaceless  (Mesa without a display: CI, llvmpipe, most boards)
//   2. EGL_EXT_platform_device        (NVIDIA/Jetson and Mesa device enumeration)
//   3. eglGetDisplay(EGL_DEFAULT_DISPLAY) with a pbuffer
// Each display gets a GLES 3.0 context made current without a surface when
// EGL_KHR_surfaceless_context allows, else with a 1x1 pbuffer. All drawing goes to FBOs.
// The context asks for reset notification when the display offers it (egl_robust_context.hpp).
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <string>
#include <vector>

#include "platform/egl_errors.hpp"
#include "platform/egl_robust_context.hpp"
#include "platform/gl_context.hpp"

namespace skin {
namespace {

bool hasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t length = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += length) {
    const bool starts = (p == list || p[-1] == ' ');
    const bool ends = (p[length] == ' ' || p[length] == '\0');
    if (starts && ends) return true;
  }
  return false;
}

std::string failed(const char* call) {
  return std::string(call) + " failed: " + eglErrorName(eglGetError());
}

// eglCreateContext with these attributes and GLES 3.0 asked for by major/minor, or by
// EGL_CONTEXT_CLIENT_VERSION where an EGL 1.4 driver refuses the major/minor attributes.
// `extra` ends with EGL_NONE. On failure *error names the call and the error.
EGLContext createWithAttributes(EGLDisplay display, EGLConfig config, const EGLint* extra,
                                std::string* error) {
  std::vector<EGLint> attributes = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0};
  for (const EGLint* a = extra; *a != EGL_NONE; ++a) attributes.push_back(*a);
  attributes.push_back(EGL_NONE);
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes.data());
  if (context != EGL_NO_CONTEXT) return context;
  EGLint err = eglGetError();
  if (err == EGL_BAD_ATTRIBUTE) {
    std::vector<EGLint> legacy = {EGL_CONTEXT_CLIENT_VERSION, 3};
    for (const EGLint* a = extra; *a != EGL_NONE; ++a) legacy.push_back(*a);
    legacy.push_back(EGL_NONE);
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, legacy.data());
    if (context != EGL_NO_CONTEXT) return context;
    err = eglGetError();
  }
  *error = std::string("eglCreateContext(GLES 3.0) failed: ") + eglErrorName(err);
  return EGL_NO_CONTEXT;
}

class EglContext final : public GlContext {
 public:
  EglContext(EGLDisplay display, EGLContext context, EGLSurface surface, std::string detail,
             bool reset_notification, std::string reset_mechanism)
      : display_(display),
        context_(context),
        surface_(surface),
        detail_(std::move(detail)),
        reset_notification_(reset_notification),
        reset_mechanism_(std::move(reset_mechanism)) {}
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
    eglReleaseThread();
  }
  const char* platformName() const override { return "egl"; }
  std::string detail() const override { return detail_; }
  void* procAddress(const char* name) const override {
    return reinterpret_cast<void*>(eglGetProcAddress(name));
  }
  bool resetNotification() const override { return reset_notification_; }
  std::string resetNotificationMechanism() const override { return reset_mechanism_; }

 private:
  EGLDisplay display_;
  EGLContext context_;
  EGLSurface surface_;
  std::string detail_;
  bool reset_notification_;
  std::string reset_mechanism_;
};

// Brings up a GLES 3 context on an initialized display; on failure returns nullptr with the
// reason in *why and leaves the display terminated.
std::unique_ptr<GlContext> contextOnDisplay(EGLDisplay display, const std::string& how,
                                            std::string* why) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    *why = failed("eglInitialize");
    return nullptr;
  }
  const char* display_extensions = eglQueryString(display, EGL_EXTENSIONS);
  const bool surfaceless = hasExtension(display_extensions, "EGL_KHR_surfaceless_context");
  if (!eglBindAPI(EGL_OPENGL_ES_API)) {
    *why = failed("eglBindAPI(EGL_OPENGL_ES_API)");
    eglTerminate(display);
    return nullptr;
  }
  EGLConfig config = nullptr;
  EGLint count = 0;
  // Prefer a config that can also back a pbuffer, so the 1x1 fallback surface is possible.
  for (EGLint surface_type : {EGL_PBUFFER_BIT, 0}) {
    const EGLint attributes[] = {EGL_RENDERABLE_TYPE,
                                 EGL_OPENGL_ES3_BIT,
                                 EGL_SURFACE_TYPE,
                                 surface_type,
                                 EGL_RED_SIZE,
                                 8,
                                 EGL_GREEN_SIZE,
                                 8,
                                 EGL_BLUE_SIZE,
                                 8,
                                 EGL_ALPHA_SIZE,
                                 8,
                                 EGL_NONE};
    if (eglChooseConfig(display, attributes, &config, 1, &count) && count > 0) break;
  }
  if (count == 0) {
    *why = "eglChooseConfig found no GLES 3 RGBA8 config (" +
           std::string(eglErrorName(eglGetError())) + ")";
    eglTerminate(display);
    return nullptr;
  }
  const EglContextResult created = createGles3Context(display, config, major, minor);
  if (created.context == EGL_NO_CONTEXT) {
    *why = created.error;
    eglTerminate(display);
    return nullptr;
  }
  EGLContext context = created.context;
  EGLSurface surface = EGL_NO_SURFACE;
  std::string surface_how = "surfaceless context";
  bool current = surfaceless && eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
  if (!current) {
    const std::string surfaceless_error = surfaceless ? std::string(eglErrorName(eglGetError()))
                                                      : "EGL_KHR_surfaceless_context absent";
    const EGLint pbuffer_attributes[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface = eglCreatePbufferSurface(display, config, pbuffer_attributes);
    if (surface == EGL_NO_SURFACE) {
      *why = "surfaceless make-current unavailable (" + surfaceless_error + ") and " +
             failed("eglCreatePbufferSurface(1x1)");
      eglDestroyContext(display, context);
      eglTerminate(display);
      return nullptr;
    }
    if (!eglMakeCurrent(display, surface, surface, context)) {
      *why = failed("eglMakeCurrent(1x1 pbuffer)");
      eglDestroySurface(display, surface);
      eglDestroyContext(display, context);
      eglTerminate(display);
      return nullptr;
    }
    surface_how = "1x1 pbuffer (" + surfaceless_error + ")";
  }
  return std::make_unique<EglContext>(display, context, surface,
                                      how + ", EGL " + std::to_string(major) + "." +
                                          std::to_string(minor) + ", " + surface_how +
                                          ", reset notification: " + created.mechanism,
                                      created.reset_notification, created.mechanism);
}

}  // namespace

EglContextResult createGles3Context(EGLDisplay display, EGLConfig config, EGLint egl_major,
                                    EGLint egl_minor) {
  EglContextResult result;
  const bool offers_ext =
      hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_EXT_create_context_robustness");
  const bool egl_1_5 = egl_major > 1 || (egl_major == 1 && egl_minor >= 5);
  // Why reset notification is off, when it is: each robust try that was refused, in order.
  std::string refused;
  if (offers_ext) {
    const EGLint ext[] = {EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY_EXT,
                          EGL_LOSE_CONTEXT_ON_RESET_EXT, EGL_NONE};
    std::string error;
    result.context = createWithAttributes(display, config, ext, &error);
    if (result.context != EGL_NO_CONTEXT) {
      result.reset_notification = true;
      result.mechanism = "EGL_EXT_create_context_robustness, lose context on reset";
      return result;
    }
    refused = "EGL_EXT_create_context_robustness refused (" + error + ")";
  }
  if (egl_1_5) {
    if (!offers_ext) refused = "EGL_EXT_create_context_robustness not offered";
    // The EGL 1.5 core attribute: drivers that know it may still not list the extension.
    const EGLint core[] = {EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY,
                           EGL_LOSE_CONTEXT_ON_RESET, EGL_NONE};
    std::string error;
    result.context = createWithAttributes(display, config, core, &error);
    if (result.context != EGL_NO_CONTEXT) {
      result.reset_notification = true;
      result.mechanism =
          "EGL 1.5 EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY, lose context on "
          "reset";
      return result;
    }
    refused += (refused.empty() ? "" : "; ") +
               std::string("EGL 1.5 EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY refused (") +
               error + ")";
  }
  if (!offers_ext && !egl_1_5) {
    refused = "EGL_EXT_create_context_robustness not offered (EGL " + std::to_string(egl_major) +
              "." + std::to_string(egl_minor) + ")";
  }
  const EGLint none[] = {EGL_NONE};
  result.context = createWithAttributes(display, config, none, &result.error);
  result.mechanism = "none: " + refused + ", plain context";
  return result;
}

std::unique_ptr<GlContext> createEglContext(std::vector<std::string>* attempts) {
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  const bool platform_base =
      hasExtension(client_extensions, "EGL_EXT_platform_base") && get_platform_display;
  std::string last_error;

  auto attempt = [&](EGLDisplay display, const std::string& how) -> std::unique_ptr<GlContext> {
    if (display == EGL_NO_DISPLAY) {
      last_error = how + ": no display (" + eglErrorName(eglGetError()) + ")";
      attempts->push_back("egl: " + last_error);
      return nullptr;
    }
    std::string why;
    auto context = contextOnDisplay(display, how, &why);
    if (!context) {
      last_error = how + ": " + why;
      attempts->push_back("egl: " + last_error);
      return nullptr;
    }
    attempts->push_back("egl: " + how + ": OK");
    return context;
  };

  // 1. Mesa's surfaceless platform.
  if (platform_base && hasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    auto context =
        attempt(get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                "EGL_MESA_platform_surfaceless");
    if (context) return context;
  } else {
    attempts->push_back("egl: EGL_MESA_platform_surfaceless not offered by the EGL client");
  }

  // 2. Device enumeration.
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (platform_base && query_devices &&
      hasExtension(client_extensions, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint device_count = 0;
    if (!query_devices(16, devices, &device_count)) {
      attempts->push_back("egl: " + failed("eglQueryDevicesEXT"));
    }
    for (EGLint i = 0; i < device_count; ++i) {
      auto context = attempt(get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                             "EGL_EXT_platform_device (device " + std::to_string(i) + " of " +
                                 std::to_string(device_count) + ")");
      if (context) return context;
    }
    if (device_count == 0) attempts->push_back("egl: EGL_EXT_platform_device lists no devices");
  } else {
    attempts->push_back("egl: EGL_EXT_platform_device not offered by the EGL client");
  }

  // 3. The default display.
  auto context = attempt(eglGetDisplay(EGL_DEFAULT_DISPLAY), "eglGetDisplay(EGL_DEFAULT_DISPLAY)");
  if (context) return context;
  throw PlatformError("egl: no display gave a GLES 3 context; last: " + last_error);
}

}  // namespace skin
