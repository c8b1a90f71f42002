// Which DRM card, connector, mode and CRTC the kiosk shows on, and whether it may: card
// selection over the primary nodes (first card with a connected connector, firmware
// framebuffers last), DRM master with back-off, and waiting for a display that is not there
// yet. Pure logic over DrmApi, so every recorded board layout is a test.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "platform/drm_api.hpp"
#include "platform/gl_context.hpp"

namespace skin {

// The machine has no DRM device, or this build has no KMS output: bad input for this machine
// (the kiosk exits 2), not a GL failure.
class KmsUnavailableError : public PlatformError {
 public:
  using PlatformError::PlatformError;
};

// Another process holds DRM master (a display manager, Plymouth, a compositor): the kiosk
// exits kKmsMasterBusyExitCode so a unit's log tells it apart from a missing display.
class KmsMasterError : public KmsUnavailableError {
 public:
  using KmsUnavailableError::KmsUnavailableError;
};
constexpr int kKmsMasterBusyExitCode = 3;

// The connector is there but has no mode of the size asked for: bad input, not worth a wait.
class KmsModeError : public KmsUnavailableError {
 public:
  using KmsUnavailableError::KmsUnavailableError;
};

struct KmsOutputSpec {
  std::string device;     // empty: the first primary node with a connected connector
  std::string connector;  // e.g. "HDMI-A-1"; empty: the first connected one
  int width = 0;          // 0: the connector's preferred mode
  int height = 0;
  // How long to wait for a display (or a DRM device) to appear; 0 = forever.
  double display_timeout_s = 5.0;
};

// simpledrm, efidrm, ofdrm: the firmware's framebuffer, which stays a card until the real
// driver takes over (and on some boards beside it). Chosen only when nothing else has a display.
bool isFirmwareFramebufferDriver(const std::string& driver);

struct KmsConnectorChoice {
  std::uint32_t connector_id = 0;
  std::string name;
  DrmModeInfo mode;
  std::uint32_t crtc_id = 0;
  int crtc_index = 0;  // in resources.crtcs, for drmWaitVBlank
};

// An open card, chosen. The caller owns fd (close it with api.close).
struct KmsCard {
  int fd = -1;
  std::string path;
  std::string driver;
  KmsConnectorChoice output;
};

// The connector (the named one, else the first connected with modes), its mode (the requested
// size, else the preferred mode, else the largest) and a CRTC on an open card. Returns false
// with `why` when the card has no such connected connector; throws KmsModeError when
// the connector is there but lacks the requested mode, PlatformError when no CRTC can drive it.
bool chooseConnector(DrmApi& api, int fd, const DrmResources& resources, const KmsOutputSpec& spec,
                     KmsConnectorChoice* choice, std::string* why);

// One pass over the primary nodes: the first card with a connected (named) connector, firmware
// framebuffers only when no other card has one; every other card closed. Throws
// KmsUnavailableError naming each card and why it was passed over. `log` gets one line per card.
KmsCard selectKmsCard(DrmApi& api, const KmsOutputSpec& spec,
                      const std::function<void(const std::string&)>& log);

// Master on the chosen card: drmIsMaster right after open, else drmSetMaster, retried with
// back-off (0.25 s doubling, `attempts` tries). When drmSetMaster is refused for permission
// (EACCES/EPERM: no CAP_SYS_ADMIN, and the fd was opened while another process held master),
// each try also opens the card afresh, which is master at once when the holder has gone, and
// keeps that fd in `card`. Throws KmsMasterError naming the likely holder.
void acquireDrmMaster(DrmApi& api, KmsCard* card, int attempts = 6);

// The process that most likely holds master ("lightdm (a display manager)"), or "".
std::string likelyMasterHolder(DrmApi& api);

// selectKmsCard until a display appears: `card_log` gets the first pass's per-card lines,
// `wait_log` one line when the wait starts (not one a second); then it waits for a hotplug event
// (udev) or re-probes every second, `tick` running every wait (systemd keep-alives). Throws
// KmsUnavailableError after spec.display_timeout_s (0: never), KmsModeError at once.
KmsCard waitForKmsCard(DrmApi& api, const KmsOutputSpec& spec,
                       const std::function<void(const std::string&)>& card_log,
                       const std::function<void(const std::string&)>& wait_log,
                       const std::function<void()>& tick);

}  // namespace skin
