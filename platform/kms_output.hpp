// A display output: EGL on GBM with DRM/KMS mode setting, the way kmscube's drm-legacy.c does
// it (a GBM surface for the window, page-flip each new front buffer), on the card, connector
// and CRTC that kms_card chose and with the pacing and hotplug handling of kms_scanout. Built
// when libdrm and libgbm are found (SKIN_HAVE_KMS); otherwise createKmsOutput says the build
// has none.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "platform/gl_context.hpp"
#include "platform/kms_card.hpp"

namespace skin {

// A current GLES 3 context whose default framebuffer is the screen.
class KmsOutput : public GlContext {
 public:
  // The mode's size: the GBM surface's, which frames are scaled into.
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual int refreshHz() const = 0;
  // Flip every round(refresh / fps) vblanks (0: every vblank).
  virtual void setTargetFps(double fps) = 0;
  // Swaps, then shows the new front buffer (KmsScanout::show). Returns false while the display
  // is unplugged (the frame was dropped). Throws KmsMasterError or PlatformError naming the call.
  virtual bool present() = 0;
  virtual double lastPresentWaitMs() const = 0;
  virtual double lastPresentIntervalMs() const = 0;
};

bool kmsAvailable();  // false when this build has no KMS output

// Waits for a display up to spec.display_timeout_s (logging once, feeding the systemd
// watchdog), takes DRM master, then builds GBM and EGL. Throws KmsUnavailableError (no DRM
// device or display within the timeout, no such mode, not built), KmsMasterError (master held
// elsewhere) or PlatformError naming the failing call and its error. `attempts` gets one line
// per step; `log` (default: stderr) the waiting, unplug and replug lines as they happen.
std::unique_ptr<KmsOutput> createKmsOutput(
    const KmsOutputSpec& spec, std::vector<std::string>* attempts,
    const std::function<void(const std::string&)>& log = nullptr);

}  // namespace skin
