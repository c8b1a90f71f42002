// A display output: EGL on GBM with DRM/KMS mode setting, the way kmscube's drm-legacy.c does
// it (pick a connector and mode, a GBM surface for the window, page-flip each new front
// buffer). Built when libdrm and libgbm are found (SKIN_HAVE_KMS); otherwise createKmsOutput
// says the build has none.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "platform/gl_context.hpp"

namespace skin {

// The machine has no DRM device, or this build has no KMS output: bad input for this machine
// (the kiosk exits 2), not a GL failure.
class KmsUnavailableError : public PlatformError {
 public:
  using PlatformError::PlatformError;
};

struct KmsOutputSpec {
  std::string device;     // empty: the first /dev/dri/cardN with a connected connector
  std::string connector;  // e.g. "HDMI-A-1"; empty: the first connected one
  int width = 0;          // 0: the connector's preferred mode
  int height = 0;
};

// A current GLES 3 context whose default framebuffer is the screen.
class KmsOutput : public GlContext {
 public:
  virtual int width() const = 0;
  virtual int height() const = 0;
  // Swaps, then shows the new front buffer: drmModeSetCrtc on the first frame, afterwards
  // drmModePageFlip and a wait for its event (vsync). Throws PlatformError naming the call.
  virtual void present() = 0;
};

bool kmsAvailable();  // false when this build has no KMS output

// Throws KmsUnavailableError (no /dev/dri, no connected connector, not built) or PlatformError
// naming the failing call and its error. `attempts` gets one line per step (device, connector,
// mode, EGL).
std::unique_ptr<KmsOutput> createKmsOutput(const KmsOutputSpec& spec,
                                           std::vector<std::string>* attempts);

}  // namespace skin
