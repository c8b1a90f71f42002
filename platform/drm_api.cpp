// The real DrmApi: every libdrm call of the kiosk's display output, the GBM buffer description,
// and udev hotplug events (when libudev was found at build time).
#include "platform/drm_api.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <gbm.h>
#include <poll.h>
#include <sys/select.h>
#include <unistd.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

#ifdef SKIN_HAVE_UDEV
#include <libudev.h>
#endif

namespace skin {
namespace {

DrmModeInfo modeOf(const drmModeModeInfo& m) {
  DrmModeInfo mode;
  mode.width = m.hdisplay;
  mode.height = m.vdisplay;
  mode.refresh_hz = static_cast<int>(m.vrefresh);
  mode.preferred = (m.type & DRM_MODE_TYPE_PREFERRED) != 0;
  mode.name = std::to_string(m.hdisplay) + "x" + std::to_string(m.vdisplay);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&m);
  mode.raw.assign(bytes, bytes + sizeof m);
  return mode;
}

// The kernel's mode when it came from the kernel; else one made from the size (fakes only).
drmModeModeInfo kernelMode(const DrmModeInfo& mode) {
  drmModeModeInfo m{};
  if (mode.raw.size() == sizeof m) std::memcpy(&m, mode.raw.data(), sizeof m);
  return m;
}

struct FlipWait {
  bool done = false;
  DrmVblank vblank;
};

void flipHandler(int, unsigned sequence, unsigned tv_sec, unsigned tv_usec, void* data) {
  auto* wait = static_cast<FlipWait*>(data);
  wait->done = true;
  wait->vblank.sequence = sequence;
  wait->vblank.time_us = static_cast<std::int64_t>(tv_sec) * 1000000 + tv_usec;
}

class SystemDrmApi final : public DrmApi {
 public:
  SystemDrmApi() {
#ifdef SKIN_HAVE_UDEV
    udev_ = udev_new();
    if (udev_ != nullptr) monitor_ = udev_monitor_new_from_netlink(udev_, "udev");
    if (monitor_ != nullptr &&
        (udev_monitor_filter_add_match_subsystem_devtype(monitor_, "drm", nullptr) < 0 ||
         udev_monitor_enable_receiving(monitor_) < 0)) {
      udev_monitor_unref(monitor_);
      monitor_ = nullptr;
    }
#endif
  }
  ~SystemDrmApi() override {
#ifdef SKIN_HAVE_UDEV
    if (monitor_ != nullptr) udev_monitor_unref(monitor_);
    if (udev_ != nullptr) udev_unref(udev_);
#endif
  }

  int primaryNodes(std::vector<std::string>* paths) override {
    drmDevicePtr devices[64];
    const int count = drmGetDevices2(0, devices, 64);
    if (count < 0) return -count;
    for (int i = 0; i < count; ++i) {
      if (devices[i]->available_nodes & (1 << DRM_NODE_PRIMARY)) {
        paths->push_back(devices[i]->nodes[DRM_NODE_PRIMARY]);
      }
    }
    drmFreeDevices(devices, count);
    return 0;
  }
  int open(const std::string& path, int* fd) override {
    *fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    return *fd < 0 ? errno : 0;
  }
  void close(int fd) override {
    ::close(fd);
  }
  std::string driverName(int fd) override {
    drmVersionPtr version = drmGetVersion(fd);
    if (version == nullptr) return "";
    std::string name(version->name, static_cast<std::size_t>(version->name_len));
    drmFreeVersion(version);
    return name;
  }
  bool isMaster(int fd) override {
    return drmIsMaster(fd) != 0;
  }
  int setMaster(int fd) override {
    return drmSetMaster(fd) == 0 ? 0 : errno;
  }

  std::optional<DrmResources> resources(int fd) override {
    drmModeRes* res = drmModeGetResources(fd);
    if (res == nullptr) return std::nullopt;
    DrmResources out;
    out.crtcs.assign(res->crtcs, res->crtcs + res->count_crtcs);
    out.connectors.assign(res->connectors, res->connectors + res->count_connectors);
    drmModeFreeResources(res);
    return out;
  }
  std::optional<DrmConnectorInfo> connector(int fd, std::uint32_t id, bool probe) override {
    drmModeConnector* c = probe ? drmModeGetConnector(fd, id) : drmModeGetConnectorCurrent(fd, id);
    if (c == nullptr) return std::nullopt;
    DrmConnectorInfo out;
    out.id = c->connector_id;
    const char* type = drmModeGetConnectorTypeName(c->connector_type);
    out.name = std::string(type ? type : "Unknown") + "-" + std::to_string(c->connector_type_id);
    out.connected = c->connection == DRM_MODE_CONNECTED;
    for (int i = 0; i < c->count_modes; ++i) out.modes.push_back(modeOf(c->modes[i]));
    out.encoder_id = c->encoder_id;
    out.encoders.assign(c->encoders, c->encoders + c->count_encoders);
    drmModeFreeConnector(c);
    return out;
  }
  std::optional<DrmEncoderInfo> encoder(int fd, std::uint32_t id) override {
    drmModeEncoder* e = drmModeGetEncoder(fd, id);
    if (e == nullptr) return std::nullopt;
    DrmEncoderInfo out{e->encoder_id, e->crtc_id, e->possible_crtcs};
    drmModeFreeEncoder(e);
    return out;
  }
  std::optional<DrmCrtcState> crtc(int fd, std::uint32_t id) override {
    drmModeCrtc* c = drmModeGetCrtc(fd, id);
    if (c == nullptr) return std::nullopt;
    DrmCrtcState out;
    out.crtc_id = c->crtc_id;
    out.fb_id = c->buffer_id;
    out.x = c->x;
    out.y = c->y;
    out.mode_valid = c->mode_valid != 0;
    if (out.mode_valid) out.mode = modeOf(c->mode);
    drmModeFreeCrtc(c);
    return out;
  }
  int setCrtc(int fd, std::uint32_t crtc_id, std::uint32_t fb_id, std::uint32_t connector_id,
              const DrmModeInfo* mode) override {
    drmModeModeInfo m = kernelMode(*mode);
    return drmModeSetCrtc(fd, crtc_id, fb_id, 0, 0, &connector_id, 1, &m) == 0 ? 0 : errno;
  }
  int addFramebufferWithModifiers(int fd, const DrmBufferInfo& b, std::uint32_t* fb_id) override {
    std::uint64_t modifiers[4] = {0, 0, 0, 0};
    for (int i = 0; i < b.planes && i < 4; ++i) modifiers[i] = b.modifier;
    return drmModeAddFB2WithModifiers(fd, b.width, b.height, b.format, b.handles, b.strides,
                                      b.offsets, modifiers, fb_id, DRM_MODE_FB_MODIFIERS) == 0
               ? 0
               : errno;
  }
  int addFramebuffer2(int fd, const DrmBufferInfo& b, std::uint32_t* fb_id) override {
    return drmModeAddFB2(fd, b.width, b.height, b.format, b.handles, b.strides, b.offsets, fb_id,
                         0) == 0
               ? 0
               : errno;
  }
  int addFramebufferLegacy(int fd, const DrmBufferInfo& b, std::uint32_t* fb_id) override {
    return drmModeAddFB(fd, b.width, b.height, 24, 32, b.strides[0], b.handles[0], fb_id) == 0
               ? 0
               : errno;
  }
  void removeFramebuffer(int fd, std::uint32_t fb_id) override {
    drmModeRmFB(fd, fb_id);
  }
  int pageFlip(int fd, std::uint32_t crtc_id, std::uint32_t fb_id) override {
    return drmModePageFlip(fd, crtc_id, fb_id, DRM_MODE_PAGE_FLIP_EVENT, &flip_) == 0 ? 0 : errno;
  }
  int waitFlip(int fd, int timeout_ms, DrmVblank* flip) override {
    flip_.done = false;
    drmEventContext events{};
    events.version = 2;
    events.page_flip_handler = flipHandler;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!flip_.done) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return ETIMEDOUT;
      pollfd p{fd, POLLIN, 0};
      const int ready = poll(&p, 1, static_cast<int>(left.count()));
      if (ready < 0 && errno == EINTR) continue;  // a signal: the flip still completes
      if (ready < 0) return errno;
      if (ready == 0) return ETIMEDOUT;
      if (drmHandleEvent(fd, &events) != 0) return errno ? errno : EIO;
    }
    *flip = flip_.vblank;
    return 0;
  }
  int waitVblank(int fd, int crtc_index, std::uint64_t sequence, DrmVblank* now) override {
    drmVBlank vbl{};
    unsigned type = sequence == 0 ? DRM_VBLANK_RELATIVE : DRM_VBLANK_ABSOLUTE;
    if (crtc_index == 1) {
      type |= DRM_VBLANK_SECONDARY;
    } else if (crtc_index > 1) {
      type |= (static_cast<unsigned>(crtc_index) << DRM_VBLANK_HIGH_CRTC_SHIFT) &
              DRM_VBLANK_HIGH_CRTC_MASK;
    }
    vbl.request.type = static_cast<drmVBlankSeqType>(type);
    vbl.request.sequence = static_cast<unsigned>(sequence);
    int result;
    do {
      result = drmWaitVBlank(fd, &vbl);
    } while (result != 0 && errno == EINTR);
    if (result != 0) return errno;
    now->sequence = vbl.reply.sequence;
    now->time_us = static_cast<std::int64_t>(vbl.reply.tval_sec) * 1000000 + vbl.reply.tval_usec;
    return 0;
  }

  bool waitHotplug(int timeout_ms) override {
#ifdef SKIN_HAVE_UDEV
    if (monitor_ != nullptr) {
      pollfd p{udev_monitor_get_fd(monitor_), POLLIN, 0};
      if (poll(&p, 1, timeout_ms) <= 0) return false;
      bool change = false;
      while (udev_device* device = udev_monitor_receive_device(monitor_)) {
        change = true;  // add/remove of a card, or a connector's "change" (HOTPLUG=1)
        udev_device_unref(device);
      }
      return change;
    }
#endif
    sleepMs(timeout_ms);
    return true;
  }
  bool hotplugByEvents() const override {
#ifdef SKIN_HAVE_UDEV
    return monitor_ != nullptr;
#else
    return false;
#endif
  }
  std::int64_t nowUs() override {
    return std::chrono::duration_cast<std::chrono::microseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  void sleepMs(int ms) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
  }
  std::vector<std::string> processNames() override {
    std::vector<std::string> names;
    DIR* proc = opendir("/proc");
    if (proc == nullptr) return names;
    while (dirent* entry = readdir(proc)) {
      if (entry->d_name[0] < '0' || entry->d_name[0] > '9') continue;
      std::ifstream comm(std::string("/proc/") + entry->d_name + "/comm");
      std::string name;
      if (std::getline(comm, name)) names.push_back(name);
    }
    closedir(proc);
    return names;
  }

 private:
  FlipWait flip_;
#ifdef SKIN_HAVE_UDEV
  udev* udev_ = nullptr;
  udev_monitor* monitor_ = nullptr;
#endif
};

}  // namespace

std::unique_ptr<DrmApi> createSystemDrmApi() {
  return std::make_unique<SystemDrmApi>();
}

DrmBufferInfo describeGbmBuffer(gbm_bo* bo) {
  DrmBufferInfo b;
  b.width = gbm_bo_get_width(bo);
  b.height = gbm_bo_get_height(bo);
  b.format = gbm_bo_get_format(bo);
  b.modifier = gbm_bo_get_modifier(bo);
  b.planes = gbm_bo_get_plane_count(bo);
  if (b.planes < 1 || b.planes > 4) b.planes = 1;
  for (int i = 0; i < b.planes; ++i) {
    b.handles[i] = gbm_bo_get_handle_for_plane(bo, i).u32;
    b.strides[i] = gbm_bo_get_stride_for_plane(bo, i);
    b.offsets[i] = gbm_bo_get_offset(bo, i);
  }
  return b;
}

}  // namespace skin
