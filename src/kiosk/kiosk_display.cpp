#include "kiosk/kiosk_display.hpp"

#include "gl/gl.hpp"
#include "gl/objects.hpp"
#include "gl/texture.hpp"
#include "platform/systemd_notify.hpp"
#include "render/renderer.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {
namespace {

// READY=1 after the first frame was shown, WATCHDOG=1 after every one (rate-limited inside).
void notifySystemd(bool* ready_sent, const std::string& where) {
  if (!*ready_sent) {
    systemdNotifyReady("presenting on " + where);
    *ready_sent = true;
  }
  systemdNotifyWatchdog();
}

class HeadlessDisplay final : public KioskDisplay {
 public:
  explicit HeadlessDisplay(std::unique_ptr<GlContext> context) : context_(std::move(context)) {}
  GlContext& context() override { return *context_; }
  void present(const Renderer&, int, int) override { notifySystemd(&ready_sent_, "headless"); }

 private:
  std::unique_ptr<GlContext> context_;
  bool ready_sent_ = false;
};

// The renderer's final image (the board's size) reaches the screen by GPU blits, nothing read
// back: when its aspect matches the mode, one blit straight to the GBM surface; else a 1:1 copy
// into a staging target of the board's size (Renderer::blitFinalImage fills (0,0)..(w,h) only)
// and a scaled blit of that into the letterbox rectangle over a black clear.
class KmsDisplay final : public KioskDisplay {
 public:
  explicit KmsDisplay(std::unique_ptr<KmsOutput> output) : output_(std::move(output)) {}
  GlContext& context() override { return *output_; }
  bool paced() const override { return true; }
  void setTargetFps(double fps) override { output_->setTargetFps(fps); }
  double lastPresentWaitMs() const override { return output_->lastPresentWaitMs(); }
  double lastPresentIntervalMs() const override { return output_->lastPresentIntervalMs(); }
  bool displayConnected() const override { return connected_; }

  void present(const Renderer& renderer, int width, int height) override {
    const int mode_w = output_->width(), mode_h = output_->height();
    const LetterboxRect box = letterbox(width, height, mode_w, mode_h);
    if (box.width == mode_w && box.height == mode_h) {
      renderer.blitFinalImage(0, mode_w, mode_h);
    } else {
      if (!staging_ || staging_.width() != width || staging_.height() != height) {
        staging_ = RenderTarget(width, height, formats::kRgba8, DepthAttachment::kNone,
                                "kms letterbox staging");
      }
      renderer.blitFinalImage(staging_.framebuffer(), width, height);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
      glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, staging_.framebuffer());
      glBlitFramebuffer(0, 0, width, height, box.x, box.y, box.x + box.width, box.y + box.height,
                        GL_COLOR_BUFFER_BIT, GL_LINEAR);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      checkGl("letterbox blit of the final image to the GBM surface");
    }
    connected_ = output_->present();
    if (connected_)
      notifySystemd(&ready_sent_, output_->detail());
    else
      systemdNotifyWatchdog();  // unplugged is not hung
  }

 private:
  std::unique_ptr<KmsOutput> output_;  // first: the staging target goes while it is current
  RenderTarget staging_;
  bool connected_ = true;
  bool ready_sent_ = false;
};

}  // namespace

LetterboxRect letterbox(int source_width, int source_height, int target_width, int target_height) {
  LetterboxRect box{0, 0, target_width, target_height};
  if (source_width <= 0 || source_height <= 0) return box;
  // Compare aspects in integers: source_w/source_h against target_w/target_h.
  const long long wide = static_cast<long long>(source_width) * target_height;
  const long long tall = static_cast<long long>(target_width) * source_height;
  if (wide > tall) {  // wider than the screen: bars above and below
    box.height = static_cast<int>(
        (static_cast<long long>(target_width) * source_height + source_width / 2) / source_width);
    box.y = (target_height - box.height) / 2;
  } else if (wide < tall) {  // narrower: bars left and right
    box.width = static_cast<int>(
        (static_cast<long long>(target_height) * source_width + source_height / 2) / source_height);
    box.x = (target_width - box.width) / 2;
  }
  return box;
}

bool parseOutputChoice(const std::string& text, OutputChoice* out, std::string* error) {
  *out = OutputChoice();
  if (text == "headless") return true;
  if (text.rfind("kms", 0) != 0 || (text.size() > 3 && text[3] != ':')) {
    *error = "--output " + text + ": expected headless or kms[:CONNECTOR[@WxH]]";
    return false;
  }
  out->kms = true;
  if (text.size() <= 4) return true;
  std::string rest = text.substr(4);
  const std::size_t at = rest.find('@');
  out->kms_spec.connector = rest.substr(0, at);
  if (at != std::string::npos) {
    const std::string size_text = rest.substr(at + 1);
    ImageSize size;
    if (!parseImageSize(size_text, &size)) {
      *error = "--output " + text + ": '" + size_text + "' is not WIDTHxHEIGHT (e.g. 1920x1080)";
      return false;
    }
    out->kms_spec.width = size.width;
    out->kms_spec.height = size.height;
  }
  return true;
}

std::unique_ptr<KioskDisplay> openKioskDisplay(const OutputChoice& choice, PlatformChoice platform,
                                               std::vector<std::string>* attempts) {
  if (choice.kms) return std::make_unique<KmsDisplay>(createKmsOutput(choice.kms_spec, attempts));
  return std::make_unique<HeadlessDisplay>(createHeadlessContext(platform, attempts));
}

const char* graphicsResetStatus() {
  GLenum status = GL_NO_ERROR;
  if (GLAD_GL_KHR_robustness && glad_glGetGraphicsResetStatusKHR) {
    status = glad_glGetGraphicsResetStatusKHR();
  } else if (GLAD_GL_EXT_robustness && glad_glGetGraphicsResetStatusEXT) {
    status = glad_glGetGraphicsResetStatusEXT();
  }
  switch (status) {
    case GL_NO_ERROR:
      return nullptr;
    case GL_GUILTY_CONTEXT_RESET_KHR:
      return "GL_GUILTY_CONTEXT_RESET";
    case GL_INNOCENT_CONTEXT_RESET_KHR:
      return "GL_INNOCENT_CONTEXT_RESET";
    case GL_UNKNOWN_CONTEXT_RESET_KHR:
      return "GL_UNKNOWN_CONTEXT_RESET";
    default:
      return "an unknown reset status";
  }
}

}  // namespace skin
