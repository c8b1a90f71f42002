// embed_head: a host program with its own EGL context, framebuffer and drawing, which asks
// skin-es to draw the built-in head into part of its frame. Headless (Mesa's surfaceless EGL),
// so it runs in CI; a kiosk would do the same on its window surface.
//
//   embed_head [OUT.ppm]   exit 0 when the frame has the host's background and a head in it
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <cstdio>
#include <fstream>
#include <vector>

#include <skin/skin.hpp>

namespace {

constexpr int kWidth = 480, kHeight = 270;
constexpr skin::api::FrameTarget kHeadRect{0, 200, 20, 260, 230};  // framebuffer set below

bool fail(const char* what) {
  std::fprintf(stderr, "embed_head: %s (EGL error 0x%x)\n", what, eglGetError());
  return false;
}

// A GLES 3 context with no surface: EGL_MESA_platform_surfaceless, else the default display.
bool makeHeadlessContext() {
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  EGLDisplay display = EGL_NO_DISPLAY;
  if (get_platform_display) {
    display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr)) {
    return fail("no EGL display");
  }
  eglBindAPI(EGL_OPENGL_ES_API);
  // EGL_SURFACE_TYPE 0: no surface at all (the default, a window, a surfaceless display has not).
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, 0,
                                   EGL_NONE};
  EGLConfig config;
  EGLint configs = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &configs) || configs == 0) {
    return fail("no GLES 3 config");
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT) return fail("no GLES 3 context");
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    return fail("cannot make the context current without a surface");
  }
  return true;
}

// The host's background: eight horizontal bands, each a scissored clear.
void drawBackground() {
  glEnable(GL_SCISSOR_TEST);
  for (int band = 0; band < 8; ++band) {
    glScissor(0, band * kHeight / 8, kWidth, kHeight / 8 + 1);
    glClearColor(0.1f + 0.1f * band, 0.2f, 0.6f - 0.05f * band, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const char* out_path = argc > 1 ? argv[1] : "embed_head.ppm";
  if (!makeHeadlessContext()) return 1;

  // The host's own framebuffer.
  GLuint color = 0, framebuffer = 0;
  glGenRenderbuffers(1, &color);
  glBindRenderbuffer(GL_RENDERBUFFER, color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, kWidth, kHeight);
  glGenFramebuffers(1, &framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  glViewport(0, 0, kWidth, kHeight);

  std::vector<unsigned char> before(kWidth * kHeight * 4), after(kWidth * kHeight * 4);
  try {
    // --- The module: a scene, a renderer on this context, a frame into part of ours. ---
    const skin::api::Scene head = skin::api::Scene::builtinHead();
    skin::api::RendererOptions options;  // board generic-mesa, its default preset
    options.get_proc_address = [](const char* name) {
      return reinterpret_cast<void*>(eglGetProcAddress(name));
    };
    skin::api::Renderer renderer(head, options);
    std::printf("embed_head: skin-es %s on %s\n", skin::api::versionString(),
                renderer.glRenderer().c_str());

    drawBackground();  // with the scissor test on: the module must not mind
    glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, before.data());
    skin::api::FrameTarget target = kHeadRect;
    target.framebuffer = framebuffer;
    const skin::api::FrameStats& stats = renderer.render(target);
    std::printf("embed_head: frame %d, preset %s, LOD %s, %.1f ms\n", stats.frame,
                stats.preset.c_str(), stats.lod.c_str(), stats.cpu_ms);
    // The host goes on drawing with its own state (scissor still on, its framebuffer bound):
    // a bar along the bottom.
    glScissor(0, 0, kWidth, 8);
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
  } catch (const skin::api::Error& e) {
    std::fprintf(stderr, "embed_head: %s\n", e.what());
    return 1;
  }
  glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, after.data());

  // Outside the rectangle the host's pixels are as it drew them (the bar aside); inside, a
  // head: skin is redder than it is green, and greener than blue.
  int host_changed = 0, skin_pixels = 0;
  for (int y = 8; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const int i = (y * kWidth + x) * 4;
      const bool inside = x >= kHeadRect.x && x < kHeadRect.x + kHeadRect.width &&
                          y >= kHeadRect.y && y < kHeadRect.y + kHeadRect.height;
      if (!inside) {
        host_changed +=
            before[i] != after[i] || before[i + 1] != after[i + 1] || before[i + 2] != after[i + 2];
      } else {
        skin_pixels += after[i] > 90 && after[i] > after[i + 1] && after[i + 1] > after[i + 2];
      }
    }
  }
  const bool bar_drawn = after[0] == 255 && after[1] == 255 && after[2] == 255;

  std::ofstream out(out_path, std::ios::binary);  // PPM, top row first
  out << "P6\n" << kWidth << " " << kHeight << "\n255\n";
  for (int y = kHeight - 1; y >= 0; --y) {
    for (int x = 0; x < kWidth; ++x)
      out.write(reinterpret_cast<char*>(&after[(y * kWidth + x) * 4]), 3);
  }
  if (!out) {
    std::fprintf(stderr, "embed_head: cannot write %s\n", out_path);
    return 1;
  }
  const int rect_pixels = kHeadRect.width * kHeadRect.height;
  std::printf(
      "embed_head: wrote %s: %d skin pixels of %d in the head's rectangle, %d host "
      "pixels changed outside it, host bar %s\n",
      out_path, skin_pixels, rect_pixels, host_changed, bar_drawn ? "drawn" : "missing");
  return host_changed == 0 && bar_drawn && skin_pixels > rect_pixels / 10 ? 0 : 1;
}
