#include "platform/kms_card.hpp"

#include <algorithm>
#include <cerrno>

namespace skin {

bool isFirmwareFramebufferDriver(const std::string& driver) {
  return driver == "simpledrm" || driver == "efidrm" || driver == "ofdrm";
}

namespace {

std::string modeName(const DrmModeInfo& m) {
  return std::to_string(m.width) + "x" + std::to_string(m.height) + "@" +
         std::to_string(m.refresh_hz) + " Hz";
}

// The requested size (the preferred mode at that size first), else the preferred mode, else
// the largest; -1 when no mode has the requested size.
int pickMode(const std::vector<DrmModeInfo>& modes, const KmsOutputSpec& spec) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(modes.size()); ++i) {
    const DrmModeInfo& m = modes[i];
    if (spec.width > 0 && (m.width != spec.width || m.height != spec.height)) continue;
    if (best < 0) {
      best = i;
      continue;
    }
    const DrmModeInfo& b = modes[best];
    if (m.preferred != b.preferred) {
      if (m.preferred) best = i;
    } else if (spec.width == 0 && !b.preferred && m.width * m.height > b.width * b.height) {
      best = i;
    }
  }
  return best;
}

struct KnownHolder {
  const char* process;
  const char* what;
};
constexpr KnownHolder kKnownHolders[] = {
    {"plymouthd", "the Plymouth boot splash"},
    {"lightdm", "a display manager"},
    {"gdm", "a display manager"},
    {"gdm3", "a display manager"},
    {"sddm", "a display manager"},
    {"Xorg", "an X server"},
    {"weston", "a compositor"},
    {"gnome-shell", "a compositor"},
    {"kwin_wayland", "a compositor"},
    {"sway", "a compositor"},
    {"cage", "a compositor"},
    {"labwc", "a compositor"},
    {"wayfire", "a compositor"},
    {"mutter", "a compositor"},
};

}  // namespace

bool chooseConnector(DrmApi& api, int fd, const DrmResources& resources, const KmsOutputSpec& spec,
                     KmsConnectorChoice* choice, std::string* why) {
  std::string seen;
  std::optional<DrmConnectorInfo> chosen;
  for (std::uint32_t id : resources.connectors) {
    std::optional<DrmConnectorInfo> c = api.connector(fd, id, /*probe=*/true);
    if (!c) continue;
    const bool usable = c->connected && !c->modes.empty();
    seen += (seen.empty() ? "" : ", ") + c->name + (usable ? " connected" : " disconnected");
    if (!chosen && usable && (spec.connector.empty() || spec.connector == c->name)) chosen = c;
  }
  if (!chosen) {
    *why = "no " +
           (spec.connector.empty() ? std::string("connected connector")
                                   : "connected " + spec.connector) +
           " (connectors: " + (seen.empty() ? "none" : seen) + ")";
    return false;
  }
  const int mode = pickMode(chosen->modes, spec);
  if (mode < 0) {
    std::string modes;
    for (const DrmModeInfo& m : chosen->modes) modes += (modes.empty() ? "" : ", ") + m.name;
    throw KmsModeError("--output kms:" + chosen->name + "@" + std::to_string(spec.width) + "x" +
                       std::to_string(spec.height) + ": no such mode (modes: " + modes + ")");
  }
  choice->connector_id = chosen->id;
  choice->name = chosen->name;
  choice->mode = chosen->modes[mode];
  // The CRTC its encoder drives now, else the first one an encoder can reach.
  choice->crtc_id = 0;
  if (chosen->encoder_id != 0) {
    if (auto e = api.encoder(fd, chosen->encoder_id)) choice->crtc_id = e->crtc_id;
  }
  for (std::size_t i = 0; i < chosen->encoders.size() && choice->crtc_id == 0; ++i) {
    auto e = api.encoder(fd, chosen->encoders[i]);
    if (!e) continue;
    for (std::size_t c = 0; c < resources.crtcs.size(); ++c) {
      if (e->possible_crtcs & (1u << c)) {
        choice->crtc_id = resources.crtcs[c];
        break;
      }
    }
  }
  if (choice->crtc_id == 0)
    throw PlatformError("--output kms:" + chosen->name + ": no CRTC can drive it");
  for (std::size_t c = 0; c < resources.crtcs.size(); ++c) {
    if (resources.crtcs[c] == choice->crtc_id) choice->crtc_index = static_cast<int>(c);
  }
  return true;
}

KmsCard selectKmsCard(DrmApi& api, const KmsOutputSpec& spec,
                      const std::function<void(const std::string&)>& log) {
  std::vector<std::string> paths;
  if (!spec.device.empty()) {
    paths.push_back(spec.device);
  } else if (const int error = api.primaryNodes(&paths); error != 0 || paths.empty()) {
    throw KmsUnavailableError(
        "--output kms: no DRM device (" +
        (error != 0 ? "drmGetDevices2: " + drmErrnoText(error) : std::string("no /dev/dri/card*")) +
        "; no DRM/KMS driver loaded, or the container does not pass /dev/dri through)");
  }
  std::string passed_over;
  KmsCard firmware;  // the first firmware framebuffer with a display, kept open as a fallback
  for (const std::string& path : paths) {
    const auto skip = [&](const std::string& why) {
      passed_over += (passed_over.empty() ? "" : "; ") + path + ": " + why;
      log("kms: " + path + ": " + why);
    };
    int fd = -1;
    if (const int error = api.open(path, &fd); error != 0) {
      skip("open failed: " + drmErrnoText(error));
      continue;
    }
    KmsCard card;
    card.fd = fd;
    card.path = path;
    card.driver = api.driverName(fd);
    const std::string label = card.driver.empty() ? "unknown driver" : card.driver;
    std::optional<DrmResources> resources = api.resources(fd);
    if (!resources) {
      skip(label + ", render-only (no KMS resources)");
      api.close(fd);
      continue;
    }
    std::string why;
    bool found = false;
    try {
      found = chooseConnector(api, fd, *resources, spec, &card.output, &why);
    } catch (...) {
      api.close(fd);
      if (firmware.fd >= 0) api.close(firmware.fd);
      throw;
    }
    if (!found) {
      skip(label + ", " + why);
      api.close(fd);
      continue;
    }
    if (isFirmwareFramebufferDriver(card.driver)) {
      if (firmware.fd < 0) {
        skip(label + " (firmware framebuffer) has " + card.output.name +
             "; kept only if no other card has a display");
        firmware = card;
      } else {
        api.close(fd);
      }
      continue;
    }
    if (firmware.fd >= 0) api.close(firmware.fd);
    log("kms: " + path + ": driver " + label + ", " + card.output.name + " " +
        modeName(card.output.mode) + ", CRTC " + std::to_string(card.output.crtc_id));
    return card;
  }
  if (firmware.fd >= 0) {
    log("kms: " + firmware.path + ": driver " + firmware.driver +
        " (firmware framebuffer: no GPU driver has taken the display; rendering may be "
        "software), " +
        firmware.output.name + " " + modeName(firmware.output.mode));
    return firmware;
  }
  throw KmsUnavailableError("--output kms: no display (" + passed_over + ")");
}

std::string likelyMasterHolder(DrmApi& api) {
  for (const std::string& name : api.processNames()) {
    for (const KnownHolder& h : kKnownHolders) {
      if (name == h.process) return name + " (" + h.what + ")";
    }
  }
  return "";
}

namespace {

// A kiosk without CAP_SYS_ADMIN (the packaged unit runs as its own user) can make an fd master
// only if that fd was master before (Linux 5.8+): one opened while Plymouth or a display
// manager held master never becomes master, however long the holder has been gone. An fd
// opened when no process is master is master at once, so a fresh open is the way in.
bool reopenAsMaster(DrmApi& api, KmsCard* card) {
  int fd = -1;
  if (api.open(card->path, &fd) != 0) return false;
  if (!api.isMaster(fd)) {
    api.close(fd);
    return false;
  }
  api.close(card->fd);
  card->fd = fd;
  return true;
}

}  // namespace

void acquireDrmMaster(DrmApi& api, KmsCard* card, int attempts) {
  if (api.isMaster(card->fd)) return;
  int delay_ms = 250;
  int error = 0;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    error = api.setMaster(card->fd);
    if (error == 0 || api.isMaster(card->fd)) return;
    if ((error == EACCES || error == EPERM) && reopenAsMaster(api, card)) return;
    if (attempt + 1 < attempts) {
      api.sleepMs(delay_ms);
      delay_ms *= 2;
    }
  }
  const std::string holder = likelyMasterHolder(api);
  throw KmsMasterError(
      "--output kms: " + card->path + " (" + card->driver +
      "): another process holds DRM master (drmSetMaster: " + drmErrnoText(error) + ", " +
      std::to_string(attempts) + " tries); likely holder: " +
      (holder.empty() ? "unknown (a display manager, Plymouth or a compositor)" : holder) +
      "; stop it or give the kiosk its own VT");
}

KmsCard waitForKmsCard(DrmApi& api, const KmsOutputSpec& spec,
                       const std::function<void(const std::string&)>& card_log,
                       const std::function<void(const std::string&)>& wait_log,
                       const std::function<void()>& tick) {
  const std::int64_t start_ms = api.nowUs() / 1000;
  bool quiet = false;  // after the first miss, the per-card lines would repeat every second
  for (;;) {
    try {
      return selectKmsCard(
          api, spec,
          quiet ? std::function<void(const std::string&)>([](const std::string&) {}) : card_log);
    } catch (const KmsModeError&) {
      throw;
    } catch (const KmsUnavailableError& e) {
      const double waited_s = static_cast<double>(api.nowUs() / 1000 - start_ms) / 1000.0;
      if (spec.display_timeout_s > 0.0 && waited_s >= spec.display_timeout_s) {
        throw KmsUnavailableError(std::string(e.what()) + "; gave up after --display-timeout " +
                                  std::to_string(static_cast<int>(spec.display_timeout_s)) + " s");
      }
      if (!quiet) {
        wait_log(
            std::string("skinrender: waiting for a display: ") + e.what() + " (" +
            (api.hotplugByEvents() ? "udev hotplug events" : "re-probing every second") +
            (spec.display_timeout_s > 0.0
                 ? ", at most " + std::to_string(static_cast<int>(spec.display_timeout_s)) + " s"
                 : ", no time limit") +
            ")");
        quiet = true;
      }
    }
    if (tick) tick();
    int wait_ms = 1000;
    if (spec.display_timeout_s > 0.0) {
      const std::int64_t left_ms = start_ms +
                                   static_cast<std::int64_t>(spec.display_timeout_s * 1000.0) -
                                   api.nowUs() / 1000;
      wait_ms = static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(1000, left_ms)));
    }
    api.waitHotplug(wait_ms);
  }
}

}  // namespace skin
