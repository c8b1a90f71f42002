#include "platform/kms_scanout.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>

namespace skin {
namespace {

std::string hex64(std::uint64_t value) {
  char text[19];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string describe(const DrmBufferInfo& b) {
  return std::to_string(b.width) + "x" + std::to_string(b.height) + ", " +
         std::to_string(b.planes) + " plane(s), modifier " + hex64(b.modifier);
}

constexpr std::int64_t kConnectorCheckUs = 1000000;  // cheap (no probe), once a second
constexpr int kFlipTimeoutMs = 1000;  // a flip takes one refresh; a second means trouble

}  // namespace

std::uint32_t createFramebuffer(DrmApi& api, int fd, const DrmBufferInfo& buffer) {
  std::uint32_t fb_id = 0;
  if (buffer.modifier != kDrmFormatModInvalid) {
    const int error = api.addFramebufferWithModifiers(fd, buffer, &fb_id);
    if (error == 0) return fb_id;
    // A linear buffer may still go through the call without modifiers (drivers without
    // DRM_CAP_ADDFB2_MODIFIERS); a tiled one would show garbage, so it stops here.
    if (buffer.modifier != kDrmFormatModLinear) {
      throw PlatformError("drmModeAddFB2WithModifiers(" + describe(buffer) +
                          ") failed: " + drmErrnoText(error));
    }
    const int plain = api.addFramebuffer2(fd, buffer, &fb_id);
    if (plain == 0) return fb_id;
    throw PlatformError("drmModeAddFB2WithModifiers(" + describe(buffer) + ") failed: " +
                        drmErrnoText(error) + "; drmModeAddFB2: " + drmErrnoText(plain));
  }
  const int error = api.addFramebuffer2(fd, buffer, &fb_id);
  if (error == 0) return fb_id;
  if (buffer.planes == 1) {  // older drivers: the legacy call, XRGB8888 as depth 24, 32 bpp
    const int legacy = api.addFramebufferLegacy(fd, buffer, &fb_id);
    if (legacy == 0) return fb_id;
    throw PlatformError("drmModeAddFB2(" + describe(buffer) + ") failed: " + drmErrnoText(error) +
                        "; drmModeAddFB: " + drmErrnoText(legacy));
  }
  throw PlatformError("drmModeAddFB2(" + describe(buffer) + ") failed: " + drmErrnoText(error));
}

int vblanksPerFrame(int refresh_hz, double target_fps) {
  if (refresh_hz <= 0 || target_fps <= 0.0) return 1;
  return std::max(1, static_cast<int>(std::lround(refresh_hz / target_fps)));
}

KmsScanout::KmsScanout(DrmApi& api, const KmsCard& card,
                       std::function<void(const std::string&)> log)
    : api_(api),
      fd_(card.fd),
      path_(card.path),
      driver_(card.driver),
      output_(card.output),
      log_(std::move(log)) {
  saved_crtc_ = api_.crtc(fd_, output_.crtc_id);
  last_check_us_ = api_.nowUs();
}

KmsScanout::~KmsScanout() {
  if (ever_set_ && saved_crtc_ && saved_crtc_->mode_valid) {
    api_.setCrtc(fd_, saved_crtc_->crtc_id, saved_crtc_->fb_id, output_.connector_id,
                 &saved_crtc_->mode);
  }
}

void KmsScanout::setTargetFps(double fps) {
  target_fps_ = fps;
  vblank_interval_ = vblanksPerFrame(output_.mode.refresh_hz, fps);
}

void KmsScanout::say(const std::string& line) const {
  if (log_) log_(line);
}

void KmsScanout::markUnplugged(const std::string& why) {
  connected_ = false;
  mode_set_ = false;
  last_flip_us_ = -1;
  say("skinrender: kms: " + output_.name + " " + why +
      ": stopped presenting; it is shown again when it comes back");
}

bool KmsScanout::checkStillConnected() {
  std::optional<DrmConnectorInfo> c = api_.connector(fd_, output_.connector_id, /*probe=*/false);
  if (!c || !c->connected) {
    markUnplugged("unplugged");
    return false;
  }
  for (const DrmModeInfo& m : c->modes) {
    if (m.width == output_.mode.width && m.height == output_.mode.height) return true;
  }
  markUnplugged("lost its " + output_.mode.name + " mode");
  return false;
}

bool KmsScanout::probeReplug() {
  std::optional<DrmConnectorInfo> c = api_.connector(fd_, output_.connector_id, /*probe=*/true);
  if (!c || !c->connected || c->modes.empty()) return false;
  // The GBM surface has the old mode's size: any mode of that size will do (the rate may differ).
  const DrmModeInfo* same = nullptr;
  for (const DrmModeInfo& m : c->modes) {
    if (m.width == output_.mode.width && m.height == output_.mode.height &&
        (same == nullptr || m.preferred || m.refresh_hz == output_.mode.refresh_hz)) {
      same = &m;
    }
  }
  if (same == nullptr) {
    throw PlatformError("kms: " + output_.name + " came back without a " +
                        std::to_string(output_.mode.width) + "x" +
                        std::to_string(output_.mode.height) +
                        " mode; the output is opened again for the new display");
  }
  output_.mode = *same;
  if (target_fps_ > 0.0) vblank_interval_ = vblanksPerFrame(output_.mode.refresh_hz, target_fps_);
  connected_ = true;
  say("skinrender: kms: " + output_.name + " is back (" + output_.mode.name + "@" +
      std::to_string(output_.mode.refresh_hz) + " Hz): presenting again");
  return true;
}

std::string KmsScanout::masterLost(const std::string& call, int error) {
  const std::string holder = likelyMasterHolder(api_);
  return call + " on " + path_ + " (" + driver_ + ") failed: " + drmErrnoText(error) +
         ": another process holds DRM master; likely holder: " +
         (holder.empty() ? "unknown (a display manager, Plymouth or a compositor)" : holder);
}

bool KmsScanout::show(std::uint32_t fb_id) {
  last_wait_ms_ = 0.0;
  last_interval_ms_ = 0.0;
  const std::int64_t now_us = api_.nowUs();
  if (!connected_) {
    if (now_us - last_check_us_ >= kConnectorCheckUs) {
      last_check_us_ = now_us;
      if (probeReplug()) return show(fb_id);
    }
    // Nothing to wait for without a display: sleep one frame so the loop keeps its rate.
    const double fps = target_fps_ > 0.0 ? target_fps_ : 60.0;
    api_.sleepMs(static_cast<int>(std::lround(1000.0 / fps)));
    return false;
  }
  if (now_us - last_check_us_ >= kConnectorCheckUs) {
    last_check_us_ = now_us;
    if (!checkStillConnected()) return show(fb_id);
  }
  if (!mode_set_) {
    const int error =
        api_.setCrtc(fd_, output_.crtc_id, fb_id, output_.connector_id, &output_.mode);
    if (error == EACCES || error == EPERM)
      throw KmsMasterError(masterLost("drmModeSetCrtc", error));
    if (error != 0) {
      if (!checkStillConnected()) return show(fb_id);
      throw PlatformError("drmModeSetCrtc(" + output_.name + ", " + output_.mode.name +
                          ") failed: " + drmErrnoText(error));
    }
    mode_set_ = ever_set_ = true;
    DrmVblank current;
    if (api_.waitVblank(fd_, output_.crtc_index, 0, &current) == 0) {
      last_sequence_ = current.sequence;
      last_flip_us_ = current.time_us;
    }
    ++flips_;
    return true;
  }
  const std::int64_t wait_start_us = api_.nowUs();
  // The flip lands on the vblank after it is issued, so issue it on the vblank before the
  // target one: every vblank_interval_ refreshes, whatever the render time below that.
  if (vblank_interval_ > 1) {
    DrmVblank reached;
    api_.waitVblank(fd_, output_.crtc_index, last_sequence_ + vblank_interval_ - 1, &reached);
  }
  if (const int error = api_.pageFlip(fd_, output_.crtc_id, fb_id); error != 0) {
    if (error == EACCES || error == EPERM)
      throw KmsMasterError(masterLost("drmModePageFlip", error));
    if (!checkStillConnected()) return show(fb_id);
    throw PlatformError("drmModePageFlip(" + output_.name + ") failed: " + drmErrnoText(error));
  }
  DrmVblank flip;
  if (const int error = api_.waitFlip(fd_, kFlipTimeoutMs, &flip); error != 0) {
    if (!checkStillConnected()) return show(fb_id);
    throw PlatformError(
        error == ETIMEDOUT ? "drmModePageFlip(" + output_.name + "): no flip event within 1 s"
                           : "waiting for the flip event on " + path_ + ": " + drmErrnoText(error));
  }
  last_wait_ms_ = static_cast<double>(api_.nowUs() - wait_start_us) / 1000.0;
  if (last_flip_us_ >= 0)
    last_interval_ms_ = static_cast<double>(flip.time_us - last_flip_us_) / 1000.0;
  last_flip_us_ = flip.time_us;
  last_sequence_ = flip.sequence;
  ++flips_;
  return true;
}

}  // namespace skin
