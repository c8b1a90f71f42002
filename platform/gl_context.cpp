#include "platform/gl_context.hpp"

#include <glad/gles2.h>

namespace skin {
namespace {

GLADapiproc loadThroughContext(void* userptr, const char* name) {
  auto* context = static_cast<const GlContext*>(userptr);
  return reinterpret_cast<GLADapiproc>(context->procAddress(name));
}

void loadEntryPoints(const GlContext& context) {
  const int version = gladLoadGLES2UserPtr(loadThroughContext, const_cast<GlContext*>(&context));
  if (version == 0 || glad_glGetString == nullptr) {
    throw PlatformError(std::string(context.platformName()) +
                        ": gladLoadGLES2 failed: the context exposes no usable GL entry points");
  }
  // Both platforms must offer the GLES 3.0 feature set: GLES 3.x, or desktop GL whose
  // ARB_ES3_compatibility (core since 4.3) compiles `#version 300 es` shaders.
  if (GLAD_VERSION_MAJOR(version) < 3 || glad_glGenVertexArrays == nullptr) {
    throw PlatformError(std::string(context.platformName()) + ": context version " +
                        std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
                        std::to_string(GLAD_VERSION_MINOR(version)) +
                        " is below the GLES 3.0 feature level this renderer needs");
  }
}

}  // namespace

bool parsePlatformChoice(const std::string& text, PlatformChoice* out) {
  if (text == "auto") {
    *out = PlatformChoice::kAuto;
  } else if (text == "egl") {
    *out = PlatformChoice::kEgl;
  } else if (text == "osmesa") {
    *out = PlatformChoice::kOsMesa;
  } else {
    return false;
  }
  return true;
}

bool osmesaAvailable() {
#ifdef SKIN_HAVE_OSMESA
  return true;
#else
  return false;
#endif
}

#ifndef SKIN_HAVE_OSMESA
std::unique_ptr<GlContext> createOsMesaContext(std::vector<std::string>* attempts) {
  attempts->push_back("osmesa: not built (OSMesa was not found at build time)");
  throw PlatformError(
      "osmesa: this build has no OSMesa platform (OSMesa was not found at build time)");
}
#endif

std::unique_ptr<GlContext> createHeadlessContext(PlatformChoice choice,
                                                 std::vector<std::string>* attempts) {
  std::unique_ptr<GlContext> context;
  if (choice == PlatformChoice::kEgl) {
    context = createEglContext(attempts);
  } else if (choice == PlatformChoice::kOsMesa) {
    context = createOsMesaContext(attempts);
  } else {
    try {
      context = createEglContext(attempts);
    } catch (const PlatformError& egl_error) {
      attempts->push_back(std::string("auto: EGL failed (") + egl_error.what() +
                          "), trying OSMesa");
      try {
        context = createOsMesaContext(attempts);
      } catch (const PlatformError& osmesa_error) {
        throw PlatformError(std::string("no headless GL platform works: ") + egl_error.what() +
                            "; " + osmesa_error.what());
      }
    }
  }
  loadEntryPoints(*context);
  return context;
}

}  // namespace skin
