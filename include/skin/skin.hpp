// skin-es: texture-space skin rendering on OpenGL ES 3, as a library a host program embeds.
//
// The host owns the GL context, the window or surface and the frame loop; this module draws a
// skin head into a rectangle of the host's framebuffer:
//
//   skin::api::Scene head = skin::api::Scene::builtinHead();   // or Scene::load("head.glb")
//   skin::api::Renderer renderer(head, {});                    // on the host's current context
//   ...each frame, host's context current...
//   renderer.render({my_fbo, 0, 0, 640, 480});                 // stats: renderer.lastFrame()
//
// Errors are exceptions of type skin::api::Error, whose what() is one line and whose kind()
// says whose fault it is. Nothing here names a GL loader or a third-party type: GL objects are
// plain `unsigned int` names (GLuint), and the entry points come from the host's
// getProcAddress (eglGetProcAddress when none is given). The library's own GLES loader is
// private to it, so a host with its own glad, or one that links libGLESv2 directly, does not
// clash with it (no glad_* or gl* symbols are exported).
//
// The GL state contract (what a frame touches and what it gives back) is written down at
// Renderer::render(). Thread rule: every call that takes or uses a Renderer runs on the thread
// whose current context the Renderer was created on; Scenes may be loaded on any thread.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "skin/export.hpp"
#include "skin/version.hpp"

namespace skin::api {

// "0.1.0": the version of the library the program runs with (the header's is SKIN_ES_VERSION).
SKIN_API const char* versionString() noexcept;

class SKIN_API Error : public std::runtime_error {
 public:
  enum class Kind {
    kBadInput,     // a file, board, preset or argument the caller gave is wrong: fix the input
    kUnsupported,  // this context cannot run the module (not GLES 3.0 class, a limit too low)
    kGl,           // the GL or driver failed during a call (out of memory, context lost, ...)
  };
  Error(Kind kind, const std::string& message);
  Kind kind() const noexcept { return kind_; }

 private:
  Kind kind_;
};

struct LoadOptions {
  std::string sidecar_path;               // empty: "<file>.skin.json" next to the file, if any
  std::vector<std::string> asset_roots;   // folders besides the file's that its URIs may reach
  std::uint64_t memory_budget_bytes = 0;  // decoded data allowed; 0: a quarter of the RAM
  bool strict = false;  // refuse, rather than warn about and draw another way, what is odd
};

// A scene ready to render: immutable and cheap to copy (copies share the data).
class SKIN_API Scene {
 public:
  // The generated head the module ships with (no file is read).
  static Scene builtinHead();
  // A glTF 2.0 file (.gltf or .glb), with its skin side-car. Every file is checked before
  // anything is allocated for it; a bad one throws Error(kBadInput) naming the file and what
  // is wrong, in one line.
  static Scene load(const std::string& path, const LoadOptions& options = {});

  const std::string& name() const;
  std::size_t objectCount() const;
  // The loader's warnings, one line each (empty for the built-in head).
  const std::vector<std::string>& warnings() const;

  struct Data;  // opaque

 private:
  friend class Renderer;
  explicit Scene(std::shared_ptr<const Data> data);
  std::shared_ptr<const Data> data_;
};

// A look-at camera in the scene's metres.
struct Camera {
  std::array<float, 3> position{0.0f, 0.0f, 0.6f};
  std::array<float, 3> target{0.0f, 0.0f, 0.0f};
  std::array<float, 3> up{0.0f, 1.0f, 0.0f};
  float vertical_fov_deg = 30.0f;
  float near_m = 0.05f;
  float far_m = 5.0f;
};

// Where a frame goes: a rectangle of a framebuffer object of the host's (0: the default
// framebuffer of the current surface), in GL window coordinates (origin at the bottom left).
struct FrameTarget {
  unsigned int framebuffer = 0;
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

struct PassTime {
  std::string pass;  // "shadow", "irradiance", "blur", "final", ...
  double ms = 0.0;   // GPU time where the context has timer queries, else CPU time to glFinish
};

struct FrameStats {
  int frame = 0;        // frames rendered by this Renderer before this one
  double cpu_ms = 0.0;  // wall time of render(), the wait for the GPU included
  double gpu_ms = 0.0;  // sum of `passes`
  std::string preset;   // the board preset the frame ran
  std::string lod;      // "near", "medium" or "far" (far reuses the previous light map)
  bool light_map_reused = false;
  bool frustum_culled = false;  // the head was outside the view: no texture-space work
  std::vector<PassTime> passes;
};

// The host's entry-point lookup; eglGetProcAddress has this shape.
using ProcAddressFunction = void* (*)(const char* name);

struct RendererOptions {
  // A shipped board's name ("rpi5", "generic-mesa", ...) or a board file's path: the presets,
  // limits and light-map formats to use.
  std::string board = "generic-mesa";
  std::string preset;  // one of the board's presets; empty: the board's default
  ProcAddressFunction get_proc_address = nullptr;  // null: eglGetProcAddress
};

class SKIN_API Renderer {
 public:
  // Needs a current GLES 3.0 context (or desktop GL with ARB_ES3_compatibility) on this thread;
  // compiles the programs and uploads the scene. Throws Error: kBadInput for a bad board or
  // preset, kUnsupported for a context below GLES 3.0, kGl when the GL fails.
  Renderer(const Scene& scene, const RendererOptions& options);
  ~Renderer();  // with the creating context current: it deletes its GL objects
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws one frame of the head into `target`'s rectangle, with `camera` (unset: the last one
  // given, at first the scene's own or one that frames the head), and waits for it to finish.
  // The rectangle is overwritten (a dark grey, linear (0.02, 0.02, 0.025), where there is no
  // head); the rest of the framebuffer is left as it was. A rectangle of a new size
  // re-allocates the module's render targets (and recompiles nothing).
  //
  // GL state contract: render() saves and restores, so the host sees them as before the call:
  //   the framebuffer bindings (draw and read), the renderbuffer binding, the current program,
  //   the vertex array, the array buffer, pixel pack/unpack buffer and generic uniform buffer
  //   bindings (the element-array buffer is the vertex array's), the active texture unit and the
  //   2D, 3D, 2D-array and cube texture bound on every unit, the sampler bound on every unit, the
  //   viewport and scissor box, the enables (depth test, blend, cull face, scissor test, stencil
  //   test, polygon offset fill, sample alpha-to-coverage, sample coverage, dither, rasterizer
  //   discard, primitive restart fixed index), the blend function, equation and colour, the colour,
  //   depth and stencil write masks, the depth function and range, the cull face and front
  //   face, the polygon offset, the clear colour, depth and stencil, the stencil functions and
  //   operations, the line width, and the pixel pack/unpack alignment and row length.
  // Besides the pixels of the rectangle it changes nothing the host can see: state outside the
  // list (indexed buffer bindings, generic vertex attribute values, transform feedback, hints,
  // the sample coverage value) it never sets, and draw/read buffers only on its own
  // framebuffers. It starts the frame from GL's initial values of the listed state, so what
  // the host left set does not change the image. It times its passes with its own queries:
  // no query of the host's may be active across the call. A GL error the host left pending is
  // reported, and cleared, as Error(kGl) before anything is drawn, so it is not blamed on a
  // pass. Throws Error(kGl) when the GL fails; the state is restored before the throw.
  const FrameStats& render(const FrameTarget& target,
                           const std::optional<Camera>& camera = std::nullopt);

  // Switches to another of the board's presets from the next frame on (which then re-allocates
  // the render targets; no GL call is made here). Throws Error(kBadInput) naming the presets
  // the board has.
  void setPreset(const std::string& preset);
  const std::string& preset() const;
  std::vector<std::string> presets() const;  // the board's, cheapest first

  const FrameStats& lastFrame() const;  // before the first frame: zeros
  // What the context is (GL_RENDERER, GL_VERSION) and what the module made of it, one line each:
  // warnings about lowered settings, formats fallen back to.
  std::string glRenderer() const;
  const std::vector<std::string>& warnings() const;

  // The last frame's image, RGBA8 sRGB, row 0 at the top, at the rectangle's size (a read-back:
  // it stalls the GPU; meant for tests and screenshots).
  std::vector<std::uint8_t> lastImageRgba8() const;

  struct Impl;  // opaque

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace skin::api
