#include "fake_drm.hpp"

#include <algorithm>

namespace fake_drm {

skin::DrmModeInfo mode(int width, int height, int refresh_hz, bool preferred) {
  skin::DrmModeInfo m;
  m.width = width;
  m.height = height;
  m.refresh_hz = refresh_hz;
  m.preferred = preferred;
  m.name = std::to_string(width) + "x" + std::to_string(height);
  return m;
}

namespace {

Connector connector(std::uint32_t id, const std::string& name, bool connected,
                    std::vector<skin::DrmModeInfo> modes, std::uint32_t encoder) {
  Connector c;
  c.id = id;
  c.name = name;
  c.connected = connected;
  c.modes = connected ? std::move(modes) : std::vector<skin::DrmModeInfo>{};
  c.encoders = {encoder};
  return c;
}

std::vector<skin::DrmModeInfo> tvModes() {
  return {mode(1920, 1080, 60, true), mode(1920, 1080, 50), mode(1280, 720, 60),
          mode(720, 480, 60)};
}

Card renderOnly(const std::string& path, const std::string& driver) {
  Card card;
  card.path = path;
  card.driver = driver;
  card.kms = false;
  return card;
}

// vc4 on a Raspberry Pi 4 (Raspberry Pi OS 12, dtoverlay=vc4-kms-v3d): two HDMI ports and
// writeback on five CRTCs (pixel valves); HDMI0 connected to a 1080p TV.
Card vc4(const std::string& path) {
  Card card;
  card.path = path;
  card.driver = "vc4";
  card.crtcs = {100, 101, 102, 103, 104};
  card.encoders = {{31, 0, 1u << 3}, {32, 0, 1u << 4}, {33, 0, 0x1f}};
  card.connectors = {connector(41, "HDMI-A-1", true, tvModes(), 31),
                     connector(42, "HDMI-A-2", false, {}, 32),
                     connector(43, "Writeback-1", false, {}, 33)};
  return card;
}

// One i.MX 8M Plus LCDIF: its own DRM device with one CRTC and one bridge chain.
Card lcdif(const std::string& path, const std::string& connector_name, bool connected) {
  Card card;
  card.path = path;
  card.driver = "imx-lcdif";
  card.crtcs = {33};
  card.encoders = {{34, 0, 1u}};
  card.connectors = {connector(35, connector_name, connected, tvModes(), 34)};
  return card;
}

}  // namespace

std::vector<Card> raspberryPi4() {
  return {renderOnly("/dev/dri/card0", "v3d"), vc4("/dev/dri/card1")};
}

std::vector<Card> imx8mPlus() {
  return {renderOnly("/dev/dri/card0", "etnaviv"), lcdif("/dev/dri/card1", "DSI-1", false),
          lcdif("/dev/dri/card2", "LVDS-1", false), lcdif("/dev/dri/card3", "HDMI-A-1", true)};
}

std::vector<Card> simpledrmAndVc4() {
  return {simpledrmOnly()[0], vc4("/dev/dri/card1")};
}

std::vector<Card> simpledrmOnly() {
  // The firmware's framebuffer: one "Unknown" connector, always connected, its one mode.
  Card card;
  card.path = "/dev/dri/card0";
  card.driver = "simpledrm";
  card.crtcs = {36};
  card.encoders = {{37, 36, 1u}};
  card.connectors = {connector(38, "Unknown-1", true, {mode(1920, 1080, 60, true)}, 37)};
  card.connectors[0].encoder_id = 37;
  return {card};
}

std::vector<Card> laptopWithUsbDisplay() {
  Card i915;
  i915.path = "/dev/dri/card0";
  i915.driver = "i915";
  i915.crtcs = {80, 81, 82};
  i915.encoders = {{90, 80, 0x7}, {91, 0, 0x7}};
  i915.connectors = {connector(95, "eDP-1", true, {mode(1920, 1200, 60, true)}, 90),
                     connector(96, "HDMI-A-1", false, {}, 91)};
  i915.connectors[0].encoder_id = 90;
  Card udl;
  udl.path = "/dev/dri/card1";
  udl.driver = "udl";
  udl.crtcs = {30};
  udl.encoders = {{31, 0, 1u}};
  udl.connectors = {connector(32, "DVI-I-1", true, {mode(1280, 1024, 60, true)}, 31)};
  return {i915, udl};
}

// --- the fake ---------------------------------------------------------------------------

void FakeDrm::scheduleHotplug(std::int64_t at_us, const std::string& card,
                              const std::string& connector_name, bool connected,
                              std::vector<skin::DrmModeInfo> modes) {
  hotplugs_.push_back({at_us, card, connector_name, connected, std::move(modes), false, {}});
}

void FakeDrm::scheduleCardAppears(std::int64_t at_us, Card card) {
  hotplugs_.push_back({at_us, card.path, "", true, {}, true, std::move(card)});
}

void FakeDrm::applyHotplugs() {
  for (auto it = hotplugs_.begin(); it != hotplugs_.end();) {
    if (it->at_us > now_us) {
      ++it;
      continue;
    }
    if (it->card_appears) {
      cards.push_back(it->new_card);
    } else if (Card* card = cardAt(it->card)) {
      for (Connector& c : card->connectors) {
        if (c.name != it->connector) continue;
        c.connected = it->connected;
        c.modes = it->connected ? (it->modes.empty() ? tvModes() : it->modes)
                                : std::vector<skin::DrmModeInfo>{};
      }
    }
    hotplug_seen_ = true;
    it = hotplugs_.erase(it);
  }
}

void FakeDrm::advanceUs(std::int64_t us) {
  now_us += us;
  applyHotplugs();
}

void FakeDrm::sleepMs(int ms) {
  slept_us += static_cast<std::int64_t>(ms) * 1000;
  advanceUs(static_cast<std::int64_t>(ms) * 1000);
}

bool FakeDrm::waitHotplug(int timeout_ms) {
  const std::int64_t end = now_us + static_cast<std::int64_t>(timeout_ms) * 1000;
  if (udev) {  // wakes at the first event
    std::int64_t first = end;
    for (const Hotplug& h : hotplugs_) first = std::min(first, std::max(h.at_us, now_us));
    now_us = first;
    hotplug_seen_ = false;
    applyHotplugs();
    return hotplug_seen_;
  }
  now_us = end;
  applyHotplugs();
  return true;
}

Card* FakeDrm::cardAt(const std::string& path) {
  for (Card& c : cards) {
    if (c.path == path) return &c;
  }
  return nullptr;
}

Card* FakeDrm::cardOf(int fd) {
  auto it = fd_paths_.find(fd);
  return it == fd_paths_.end() ? nullptr : cardAt(it->second);
}

int FakeDrm::primaryNodes(std::vector<std::string>* paths) {
  if (enumerate_errno != 0) return enumerate_errno;
  for (const Card& c : cards) paths->push_back(c.path);
  return 0;
}

int FakeDrm::open(const std::string& path, int* fd) {
  Card* card = cardAt(path);
  if (card == nullptr) return ENOENT;
  if (card->open_errno != 0) return card->open_errno;
  *fd = next_fd_++;
  fd_paths_[*fd] = path;
  if (card->unprivileged && (card->master_on_open ||
                             (card->master_free_at_us >= 0 && now_us >= card->master_free_at_us))) {
    master_fds_.insert(*fd);
  }
  open_fds.insert(*fd);
  opened.push_back(path);
  return 0;
}

void FakeDrm::close(int fd) {
  open_fds.erase(fd);
  fd_paths_.erase(fd);
  master_fds_.erase(fd);
}

std::string FakeDrm::driverName(int fd) {
  Card* card = cardOf(fd);
  return card ? card->driver : "";
}

bool FakeDrm::isMaster(int fd) {
  Card* card = cardOf(fd);
  if (card == nullptr) return false;
  if (card->unprivileged) return master_fds_.count(fd) > 0;
  return card->master_on_open || (card->master_free_at_us >= 0 &&
                                  now_us >= card->master_free_at_us && set_master_calls > 0);
}

int FakeDrm::setMaster(int fd) {
  ++set_master_calls;
  Card* card = cardOf(fd);
  if (card == nullptr) return EBADF;
  if (card->unprivileged) return master_fds_.count(fd) ? 0 : EACCES;
  if (card->master_on_open) return 0;
  if (card->master_free_at_us >= 0 && now_us >= card->master_free_at_us) return 0;
  return card->set_master_errno;
}

std::optional<skin::DrmResources> FakeDrm::resources(int fd) {
  Card* card = cardOf(fd);
  if (card == nullptr || !card->kms) return std::nullopt;
  skin::DrmResources r;
  r.crtcs = card->crtcs;
  for (const Connector& c : card->connectors) r.connectors.push_back(c.id);
  return r;
}

std::optional<skin::DrmConnectorInfo> FakeDrm::connector(int fd, std::uint32_t id, bool) {
  Card* card = cardOf(fd);
  if (card == nullptr) return std::nullopt;
  for (const Connector& c : card->connectors) {
    if (c.id != id) continue;
    skin::DrmConnectorInfo info;
    info.id = c.id;
    info.name = c.name;
    info.connected = c.connected;
    info.modes = c.modes;
    info.encoder_id = c.encoder_id;
    info.encoders = c.encoders;
    return info;
  }
  return std::nullopt;
}

std::optional<skin::DrmEncoderInfo> FakeDrm::encoder(int fd, std::uint32_t id) {
  Card* card = cardOf(fd);
  if (card == nullptr) return std::nullopt;
  for (const skin::DrmEncoderInfo& e : card->encoders) {
    if (e.id == id) return e;
  }
  return std::nullopt;
}

std::optional<skin::DrmCrtcState> FakeDrm::crtc(int fd, std::uint32_t id) {
  Card* card = cardOf(fd);
  if (card == nullptr) return std::nullopt;
  skin::DrmCrtcState state;  // the console's framebuffer, 1920x1080
  state.crtc_id = id;
  state.fb_id = 7;
  state.mode_valid = true;
  state.mode = mode(1920, 1080, 60, true);
  return state;
}

int FakeDrm::setCrtc(int fd, std::uint32_t, std::uint32_t fb_id, std::uint32_t,
                     const skin::DrmModeInfo* m) {
  Card* card = cardOf(fd);
  if (card == nullptr) return EBADF;
  if (card->set_crtc_errno != 0) return card->set_crtc_errno;
  ++set_crtc_calls;
  last_set_crtc_fb = fb_id;
  if (m != nullptr && m->refresh_hz > 0) refresh_hz_ = m->refresh_hz;
  flip_pending_ = false;
  return 0;
}

int FakeDrm::addFramebufferWithModifiers(int fd, const skin::DrmBufferInfo& buffer,
                                         std::uint32_t* fb_id) {
  framebuffer_calls.push_back({"AddFB2WithModifiers", buffer});
  Card* card = cardOf(fd);
  if (card == nullptr) return EBADF;
  if (!card->modifiers) return EINVAL;  // the kernel without DRM_CAP_ADDFB2_MODIFIERS
  *fb_id = next_fb_++;
  return 0;
}

int FakeDrm::addFramebuffer2(int fd, const skin::DrmBufferInfo& buffer, std::uint32_t* fb_id) {
  framebuffer_calls.push_back({"AddFB2", buffer});
  Card* card = cardOf(fd);
  if (card == nullptr) return EBADF;
  if (card->add_fb2_errno != 0) return card->add_fb2_errno;
  *fb_id = next_fb_++;
  return 0;
}

int FakeDrm::addFramebufferLegacy(int fd, const skin::DrmBufferInfo& buffer, std::uint32_t* fb_id) {
  framebuffer_calls.push_back({"AddFB", buffer});
  Card* card = cardOf(fd);
  if (card == nullptr) return EBADF;
  if (card->add_fb_legacy_errno != 0) return card->add_fb_legacy_errno;
  *fb_id = next_fb_++;
  return 0;
}

void FakeDrm::removeFramebuffer(int, std::uint32_t fb_id) {
  removed_framebuffers.push_back(fb_id);
}

// Integer vblank times (vblank k at ceil(k * 1e6 / hz) us), so that sequenceAt(vblankTime(k))
// is exactly k: floating-point periods put some vblanks a rounding below their own time.
std::uint64_t FakeDrm::sequenceAt(std::int64_t t_us) const {
  return static_cast<std::uint64_t>(t_us * refresh_hz_ / 1000000);
}

std::int64_t FakeDrm::vblankTimeUs(std::uint64_t sequence) const {
  return (static_cast<std::int64_t>(sequence) * 1000000 + refresh_hz_ - 1) / refresh_hz_;
}

int FakeDrm::pageFlip(int fd, std::uint32_t, std::uint32_t) {
  Card* card = cardOf(fd);
  if (card == nullptr) return EBADF;
  if (card->page_flip_errno != 0) return card->page_flip_errno;
  if (flip_pending_) return EBUSY;
  flip_pending_ = true;
  flip_sequence_ = sequenceAt(now_us) + 1;  // lands on the next vblank
  return 0;
}

int FakeDrm::waitFlip(int, int timeout_ms, skin::DrmVblank* flip) {
  if (!flip_pending_) {
    advanceUs(static_cast<std::int64_t>(timeout_ms) * 1000);
    return ETIMEDOUT;
  }
  const std::int64_t at = vblankTimeUs(flip_sequence_);
  if (at > now_us) advanceUs(at - now_us);
  flip_pending_ = false;
  flip->sequence = flip_sequence_;
  flip->time_us = at;
  flip_times_us.push_back(at);
  return 0;
}

int FakeDrm::waitVblank(int, int, std::uint64_t sequence, skin::DrmVblank* now) {
  if (sequence > sequenceAt(now_us)) {
    advanceUs(vblankTimeUs(sequence) - now_us);
  }
  now->sequence = sequenceAt(now_us);  // and, as the kernel does, that vblank's time
  now->time_us = vblankTimeUs(now->sequence);
  return 0;
}

}  // namespace fake_drm
