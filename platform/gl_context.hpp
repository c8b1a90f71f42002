// A headless OpenGL (ES) context. Rendering always goes to framebuffer objects, so a context
// needs no window; which platform created it matters only for the proc-address lookup and for
// reporting.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gl/capabilities.hpp"

namespace skin {

// A context could not be created, or the GL entry points could not be loaded.
class PlatformError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PlatformChoice { kAuto, kEgl, kOsMesa };
bool parsePlatformChoice(const std::string& text, PlatformChoice* out);
bool osmesaAvailable();  // false when this build has no OSMesa (Mesa >= 25.1 dropped it)

class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // "egl" or "osmesa"
  virtual const char* platformName() const = 0;
  // How the platform got its display, e.g. "EGL_MESA_platform_surfaceless, surfaceless context".
  virtual std::string detail() const = 0;
  virtual void* procAddress(const char* name) const = 0;
  // Whether the context was created with reset notification (lose context on reset), so that
  // glGetGraphicsResetStatus can report a GPU reset instead of the next call hanging or
  // returning garbage. Without it a reset cannot be seen and only GL errors are.
  virtual bool resetNotification() const { return false; }
  // How reset notification was had, or why not, for the stats and `--verbose`, e.g.
  // "EGL_EXT_create_context_robustness, lose context on reset" or "none: OSMesa has no reset
  // notification".
  virtual std::string resetNotificationMechanism() const {
    return "none: this platform does not report it";
  }

 protected:
  GlContext() = default;
};

// The capabilities of `context`, which must be current.
inline GlCapabilities detectCapabilities(const GlContext& context) {
  return detectCapabilities([&context](const char* name) { return context.procAddress(name); });
}

// Creates a context, makes it current and loads the GL entry points through glad. `attempts`
// receives one line per fallback step tried (also on success), so a user can see what
// happened; on failure the PlatformError message names the last failing call and error.
std::unique_ptr<GlContext> createHeadlessContext(PlatformChoice choice,
                                                 std::vector<std::string>* attempts);

// Platform constructors, used by createHeadlessContext. Each throws PlatformError.
std::unique_ptr<GlContext> createEglContext(std::vector<std::string>* attempts);
std::unique_ptr<GlContext> createOsMesaContext(std::vector<std::string>* attempts);

}  // namespace skin
