// OSMesa: Mesa's off-screen software context, the fallback where EGL cannot be had. It gives
// desktop GL core, whose ARB_ES3_compatibility compiles the same `#version 300 es` shaders.
// Mesa removed OSMesa in 25.1, so this file is only built when it is found. It has no reset
// notification (GlContext::resetNotification() stays false).
#include <GL/osmesa.h>

#include <string>
#include <vector>

#include "platform/gl_context.hpp"

namespace skin {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(OSMesaContext context, std::string detail)
      : context_(context), detail_(std::move(detail)) {}
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }
  const char* platformName() const override { return "osmesa"; }
  std::string detail() const override { return detail_; }
  void* procAddress(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }
  std::string resetNotificationMechanism() const override {
    // OSMesaCreateContextAttribs takes no reset-notification or robustness attribute, and a
    // software rasterizer has no GPU to reset.
    return "none: OSMesa has no reset notification";
  }
  // OSMesa needs a client buffer to make a context current even though all drawing goes to
  // FBOs; a 1x1 one is enough.
  unsigned char* buffer() { return buffer_; }

 private:
  OSMesaContext context_;
  std::string detail_;
  unsigned char buffer_[4] = {0, 0, 0, 0};
};

}  // namespace

std::unique_ptr<GlContext> createOsMesaContext(std::vector<std::string>* attempts) {
  std::string last;
  for (int minor : {5, 3}) {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              4,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              minor,
                              0};
    OSMesaContext raw = OSMesaCreateContextAttribs(attributes, nullptr);
    const std::string what = "OSMesaCreateContextAttribs(GL 4." + std::to_string(minor) + " core)";
    if (raw == nullptr) {
      last = what + " failed";
      attempts->push_back("osmesa: " + last);
      continue;
    }
    auto context = std::make_unique<OsMesaContext>(
        raw, "desktop GL 4." + std::to_string(minor) + " core profile");
    if (!OSMesaMakeCurrent(raw, context->buffer(), 0x1401 /* GL_UNSIGNED_BYTE */, 1, 1)) {
      last = "OSMesaMakeCurrent(1x1) failed";
      attempts->push_back("osmesa: " + last);
      continue;
    }
    attempts->push_back("osmesa: " + what + ": OK");
    return context;
  }
  throw PlatformError("osmesa: " + last);
}

}  // namespace skin
