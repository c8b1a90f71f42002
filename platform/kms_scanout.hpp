// Showing buffers on the chosen CRTC: framebuffers that carry the buffer's layout modifier, the
// first drmModeSetCrtc, then page flips paced to the board's frame rate in whole vblanks, and
// what happens when the display goes away and comes back. Pure logic over DrmApi (no GBM, no
// EGL): the GBM output hands it buffers, the tests hand it recorded ones.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "platform/drm_api.hpp"
#include "platform/kms_card.hpp"

namespace skin {

// A DRM framebuffer for `buffer`: drmModeAddFB2WithModifiers when the buffer has a valid
// modifier (tiled layouts need it: without, the scanout reads the tiles as lines), else
// drmModeAddFB2, and for linear buffers the legacy drmModeAddFB last. Throws PlatformError
// naming the first call that failed and its errno (the later fallbacks' errors follow it).
std::uint32_t createFramebuffer(DrmApi& api, int fd, const DrmBufferInfo& buffer);

// Vblanks per shown frame for a board's target rate: round(refresh / target), at least 1.
int vblanksPerFrame(int refresh_hz, double target_fps);

class KmsScanout {
 public:
  // Does not own card.fd. Remembers what the CRTC showed, to restore it on destruction.
  KmsScanout(DrmApi& api, const KmsCard& card,
             std::function<void(const std::string&)> log = nullptr);
  ~KmsScanout();
  KmsScanout(const KmsScanout&) = delete;
  KmsScanout& operator=(const KmsScanout&) = delete;

  void setTargetFps(double fps);
  int vblankInterval() const { return vblank_interval_; }
  const DrmModeInfo& mode() const { return output_.mode; }
  const std::string& connectorName() const { return output_.name; }

  // Puts `fb_id` on screen: drmModeSetCrtc the first time (and after a replug), afterwards a
  // page flip issued so it lands vblankInterval() vblanks after the previous one, and waits for
  // it. Returns true when it is on screen (the previous buffer may be released), false while the
  // display is unplugged (nothing was shown: release this buffer; the call slept one frame).
  // Throws KmsMasterError when master was taken (EACCES), PlatformError on other failures and
  // when the display came back without the mode's size (the output must be rebuilt).
  bool show(std::uint32_t fb_id);

  bool displayConnected() const { return connected_; }
  // Of the last show(): time spent waiting for the vblank and the flip (not rendering), and
  // the time between the last two flips' kernel timestamps (0 until there are two).
  double lastPresentWaitMs() const { return last_wait_ms_; }
  double lastPresentIntervalMs() const { return last_interval_ms_; }
  std::int64_t flips() const { return flips_; }

 private:
  bool checkStillConnected();
  bool probeReplug();
  void markUnplugged(const std::string& why);
  void say(const std::string& line) const;
  std::string masterLost(const std::string& call, int error);

  DrmApi& api_;
  int fd_;
  std::string path_;
  std::string driver_;
  KmsConnectorChoice output_;
  std::function<void(const std::string&)> log_;
  std::optional<DrmCrtcState> saved_crtc_;
  bool ever_set_ = false;
  bool mode_set_ = false;
  bool connected_ = true;
  int vblank_interval_ = 1;
  double target_fps_ = 0.0;  // 0: every vblank
  std::uint64_t last_sequence_ = 0;
  std::int64_t last_flip_us_ = -1;
  std::int64_t last_check_us_ = 0;
  double last_wait_ms_ = 0.0;
  double last_interval_ms_ = 0.0;
  std::int64_t flips_ = 0;
};

}  // namespace skin
