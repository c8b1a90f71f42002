#include "kiosk_display.hpp"

#include <cstdio>

#include "gl/gl.hpp"
#include "gl/objects.hpp"
#include "render/renderer.hpp"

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

// The renderer's final image reaches the screen through a CPU read-back, an upload into one
// texture, and a blit to the default framebuffer (the GBM surface). A GPU handle to the final
// target would save the round trip; the read-back is correct meanwhile.
class KmsDisplay final : public KioskDisplay {
 public:
  explicit KmsDisplay(std::unique_ptr<KmsOutput> output) : output_(std::move(output)) {}
  ~KmsDisplay() override {
    framebuffer_ = FramebufferName();  // GL objects go before the context
    texture_ = TextureName();
  }
  GlContext& context() override { return *output_; }
  int width() const override { return output_->width(); }
  int height() const override { return output_->height(); }
  bool paced() const override { return true; }

  void present(const Renderer& renderer, int w, int h) override {
    const std::vector<std::uint8_t> image = renderer.finalImageRgba8();
    if (!texture_) {
      texture_ = genTexture();
      framebuffer_ = genFramebuffer();
    }
    glBindTexture(GL_TEXTURE_2D, texture_.get());
    if (w != texture_width_ || h != texture_height_) {
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.data());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      texture_width_ = w;
      texture_height_ = h;
      glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.get());
      glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                             texture_.get(), 0);
    } else {
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.data());
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.get());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glViewport(0, 0, output_->width(), output_->height());
    // Row 0 of the image is the top; uploaded as-is it is the texture's bottom row, so the blit
    // flips Y.
    glBlitFramebuffer(0, 0, w, h, 0, output_->height(), output_->width(), 0, GL_COLOR_BUFFER_BIT,
                      w == output_->width() && h == output_->height() ? GL_NEAREST : GL_LINEAR);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGl("kiosk present (upload + blit to the GBM surface)");
    output_->present();
  }

 private:
  std::unique_ptr<KmsOutput> output_;
  TextureName texture_;
  FramebufferName framebuffer_;
  int texture_width_ = 0;
  int texture_height_ = 0;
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
    const std::string size = rest.substr(at + 1);
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
        w < 1 || h < 1 || w > 16384 || h > 16384) {
      *error = "--output " + text + ": '" + size + "' is not WIDTHxHEIGHT (e.g. 1920x1080)";
      return false;
    }
    out->kms_spec.width = w;
    out->kms_spec.height = h;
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
