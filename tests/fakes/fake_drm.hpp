// A scripted stand-in for the libdrm calls behind skin::DrmApi (platform/drm_api.hpp), as
// fake_gpiod is for libgpiod: recorded boards (cards with their driver, connectors with EDID
// modes, encoders and CRTCs), flip events on a fake vblank clock, hotplug at scripted times,
// and errors by errno. Time is the fake's own: sleeps and waits advance it, nothing blocks.
#pragma once

#include <cerrno>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "platform/drm_api.hpp"

namespace fake_drm {

struct Connector {
  std::uint32_t id = 0;
  std::string name;  // "HDMI-A-1"
  bool connected = false;
  std::vector<skin::DrmModeInfo> modes;
  std::uint32_t encoder_id = 0;
  std::vector<std::uint32_t> encoders;
};

struct Card {
  std::string path;  // "/dev/dri/card1"
  std::string driver;
  bool kms = true;  // false: render-only (drmModeGetResources fails), like v3d or etnaviv
  std::vector<std::uint32_t> crtcs;
  std::vector<Connector> connectors;
  std::vector<skin::DrmEncoderInfo> encoders;
  int open_errno = 0;
  bool master_on_open = true;           // false: another process holds master
  int set_master_errno = EBUSY;         // what drmSetMaster returns while master is held
  std::int64_t master_free_at_us = -1;  // the holder lets go at this time (-1: never)
  // The kiosk runs as its own user (no CAP_SYS_ADMIN), as the packaged unit does: since Linux
  // 5.10 drmSetMaster then fails with EACCES on an fd that was never master, even once the
  // holder has gone, while a fresh open with no master is master at once.
  bool unprivileged = false;
  int set_crtc_errno = 0;
  int page_flip_errno = 0;
  bool modifiers = true;  // DRM_CAP_ADDFB2_MODIFIERS
  int add_fb2_errno = 0;  // drmModeAddFB2 (no modifiers) fails with this
  int add_fb_legacy_errno = 0;
};

// A mode as an EDID would list it.
skin::DrmModeInfo mode(int width, int height, int refresh_hz, bool preferred = false);

// The recorded boards (see the notes in fake_drm.cpp for where each layout comes from).
std::vector<Card> raspberryPi4();          // card0 v3d render-only, card1 vc4 HDMI-A-1 connected
std::vector<Card> imx8mPlus();             // card0 etnaviv, card1..3 imx-lcdif: DSI, LVDS, HDMI
std::vector<Card> simpledrmAndVc4();       // card0 simpledrm (firmware fb), card1 vc4 HDMI-A-1
std::vector<Card> simpledrmOnly();         // vc4 not probed yet
std::vector<Card> laptopWithUsbDisplay();  // card0 i915 eDP-1, card1 udl DVI-I-1

struct FramebufferCall {
  std::string call;  // "AddFB2WithModifiers", "AddFB2", "AddFB"
  skin::DrmBufferInfo buffer;
};

class FakeDrm final : public skin::DrmApi {
 public:
  explicit FakeDrm(std::vector<Card> cards = {}) : cards(std::move(cards)) {}

  std::vector<Card> cards;  // in the kernel's order
  int enumerate_errno = 0;  // drmGetDevices2 fails (ENOENT: no /dev/dri)
  bool udev = false;        // hotplug by events (else a timer)
  std::vector<std::string> processes = {"systemd", "sshd"};
  std::int64_t now_us = 0;

  // At `at_us` the connector changes (a cable, a TV turned on) and udev reports it.
  void scheduleHotplug(std::int64_t at_us, const std::string& card, const std::string& connector,
                       bool connected, std::vector<skin::DrmModeInfo> modes = {});
  // The card itself appears at `at_us` (a driver probing late); until then it is not listed.
  void scheduleCardAppears(std::int64_t at_us, Card card);
  void advanceUs(std::int64_t us);

  // What happened.
  std::set<int> open_fds;
  std::vector<std::string> opened;  // paths, in order
  std::vector<FramebufferCall> framebuffer_calls;
  std::vector<std::uint32_t> removed_framebuffers;
  int set_crtc_calls = 0;
  std::uint32_t last_set_crtc_fb = 0;
  std::vector<std::int64_t> flip_times_us;  // kernel timestamps of completed flips
  int set_master_calls = 0;
  std::int64_t slept_us = 0;

  // DrmApi
  int primaryNodes(std::vector<std::string>* paths) override;
  int open(const std::string& path, int* fd) override;
  void close(int fd) override;
  std::string driverName(int fd) override;
  bool isMaster(int fd) override;
  int setMaster(int fd) override;
  std::optional<skin::DrmResources> resources(int fd) override;
  std::optional<skin::DrmConnectorInfo> connector(int fd, std::uint32_t id, bool probe) override;
  std::optional<skin::DrmEncoderInfo> encoder(int fd, std::uint32_t id) override;
  std::optional<skin::DrmCrtcState> crtc(int fd, std::uint32_t id) override;
  int setCrtc(int fd, std::uint32_t crtc_id, std::uint32_t fb_id, std::uint32_t connector_id,
              const skin::DrmModeInfo* mode) override;
  int addFramebufferWithModifiers(int fd, const skin::DrmBufferInfo& buffer,
                                  std::uint32_t* fb_id) override;
  int addFramebuffer2(int fd, const skin::DrmBufferInfo& buffer, std::uint32_t* fb_id) override;
  int addFramebufferLegacy(int fd, const skin::DrmBufferInfo& buffer,
                           std::uint32_t* fb_id) override;
  void removeFramebuffer(int fd, std::uint32_t fb_id) override;
  int pageFlip(int fd, std::uint32_t crtc_id, std::uint32_t fb_id) override;
  int waitFlip(int fd, int timeout_ms, skin::DrmVblank* flip) override;
  int waitVblank(int fd, int crtc_index, std::uint64_t sequence, skin::DrmVblank* now) override;
  bool waitHotplug(int timeout_ms) override;
  bool hotplugByEvents() const override { return udev; }
  std::int64_t nowUs() override { return now_us; }
  void sleepMs(int ms) override;
  std::vector<std::string> processNames() override { return processes; }

  Card* cardOf(int fd);
  Card* cardAt(const std::string& path);

 private:
  struct Hotplug {
    std::int64_t at_us;
    std::string card, connector;
    bool connected;
    std::vector<skin::DrmModeInfo> modes;
    bool card_appears;
    Card new_card;
  };
  std::uint64_t sequenceAt(std::int64_t t_us) const;
  std::int64_t vblankTimeUs(std::uint64_t sequence) const;
  void applyHotplugs();

  std::vector<Hotplug> hotplugs_;
  std::map<int, std::string> fd_paths_;
  std::set<int> master_fds_;  // unprivileged cards: the fds that were master when opened
  int next_fd_ = 100;
  std::uint32_t next_fb_ = 500;
  int refresh_hz_ = 60;
  bool flip_pending_ = false;
  std::uint64_t flip_sequence_ = 0;
  bool hotplug_seen_ = false;
};

}  // namespace fake_drm
