// Where kiosk frames go: nowhere but FBOs (headless; frames are seen through --dump-every) or
// the screen through KMS/GBM. Either way the renderer draws into its own targets on the
// display's context, and present() puts the final image on screen.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "platform/gl_context.hpp"
#include "platform/kms_output.hpp"

namespace skin {

class Renderer;

struct OutputChoice {
  bool kms = false;
  KmsOutputSpec kms_spec;
};

// "headless", "kms", "kms:HDMI-A-1", "kms:HDMI-A-1@1920x1080"; false with the reason.
bool parseOutputChoice(const std::string& text, OutputChoice* out, std::string* error);

class KioskDisplay {
 public:
  virtual ~KioskDisplay() = default;
  virtual GlContext& context() = 0;
  // The size frames must have to fill the screen; 0x0 headless (the board's size is used).
  virtual int width() const { return 0; }
  virtual int height() const { return 0; }
  // Shows the frame just rendered (headless: nothing); on a display it waits for vsync.
  virtual void present(const Renderer& renderer, int width, int height) = 0;
  virtual bool paced() const { return false; }  // true when present() waits for vsync
};

// Throws PlatformError (KmsUnavailableError for a machine or build without KMS).
std::unique_ptr<KioskDisplay> openKioskDisplay(const OutputChoice& choice, PlatformChoice platform,
                                               std::vector<std::string>* attempts);

// The context's reset status by name ("GL_GUILTY_CONTEXT_RESET") when KHR/EXT_robustness is
// there and reports one; nullptr otherwise (no reset, or no way to ask).
const char* graphicsResetStatus();

}  // namespace skin
