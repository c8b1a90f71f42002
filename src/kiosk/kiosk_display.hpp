// Where kiosk frames go: nowhere but FBOs (headless; frames are seen through --dump-every) or
// the screen through KMS/GBM. Either way the renderer draws into its own targets on the
// display's context, at the board's size, and present() puts the final image on screen,
// scaled to the mode with its aspect kept (black bars), flipped every round(refresh/target)
// vblanks. Both feed the systemd watchdog from present(), so a hang in the swap stops it.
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
  KmsOutputSpec kms_spec;  // kms_spec.display_timeout_s: --display-timeout (0: wait forever)
};

// The largest rectangle of the source's aspect inside the destination, centred: where a frame
// of the board's size lands on the mode (letterbox or pillarbox bars around it).
struct LetterboxRect {
  int x = 0, y = 0, width = 0, height = 0;
};
LetterboxRect letterbox(int source_width, int source_height, int target_width, int target_height);

// "headless", "kms", "kms:HDMI-A-1", "kms:HDMI-A-1@1920x1080"; false with the reason.
bool parseOutputChoice(const std::string& text, OutputChoice* out, std::string* error);

class KioskDisplay {
 public:
  virtual ~KioskDisplay() = default;
  virtual GlContext& context() = 0;
  // A size frames must have; 0x0: the board's size (headless and KMS alike: the blit scales).
  virtual int width() const { return 0; }
  virtual int height() const { return 0; }
  // Shows the frame just rendered (headless: nothing); on a display it waits for the flip.
  virtual void present(const Renderer& renderer, int width, int height) = 0;
  virtual bool paced() const { return false; }  // true when present() waits for vsync
  // The board's frame rate: KMS flips every round(refresh / fps) vblanks (default: every one).
  virtual void setTargetFps(double) {}
  // Of the last present(): time spent waiting for vblank and flip (part of the loop's frame
  // time that is not rendering), and the time between the last two flips (0 headless).
  virtual double lastPresentWaitMs() const { return 0.0; }
  virtual double lastPresentIntervalMs() const { return 0.0; }
  virtual bool displayConnected() const { return true; }  // false while unplugged
};

// Throws PlatformError (KmsUnavailableError for a machine or build without KMS).
std::unique_ptr<KioskDisplay> openKioskDisplay(const OutputChoice& choice, PlatformChoice platform,
                                               std::vector<std::string>* attempts);

// The context's reset status by name ("GL_GUILTY_CONTEXT_RESET") when KHR/EXT_robustness is
// there and reports one; nullptr otherwise (no reset, or no way to ask).
const char* graphicsResetStatus();

}  // namespace skin
