#include "kiosk/kiosk_display.hpp"

#include "gl/gl.hpp"
#include "gl/objects.hpp"
#include "render/renderer.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {
namespace {

class HeadlessDisplay final : public KioskDisplay {
 public:
  explicit HeadlessDisplay(std::unique_ptr<GlContext> context) : context_(std::move(context)) {}
  GlContext& context() override { return *context_; }
  void present(const Renderer&, int, int) override {}

 private:
  std::unique_ptr<GlContext> context_;
};

// The renderer's final image reaches the screen by one GPU blit from its final target to the
// default framebuffer (the GBM surface), scaled if the mode differs from the render size: no
// read-back, no upload, nothing leaves the GPU.
class KmsDisplay final : public KioskDisplay {
 public:
  explicit KmsDisplay(std::unique_ptr<KmsOutput> output) : output_(std::move(output)) {}
  GlContext& context() override { return *output_; }
  int width() const override { return output_->width(); }
  int height() const override { return output_->height(); }
  bool paced() const override { return true; }

  void present(const Renderer& renderer, int, int) override {
    renderer.blitFinalImage(0, output_->width(), output_->height());
    output_->present();
  }

 private:
  std::unique_ptr<KmsOutput> output_;
};

}  // namespace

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
