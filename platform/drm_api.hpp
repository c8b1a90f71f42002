// The DRM/KMS calls the kiosk's display output makes, behind one small interface: the real one
// (drm_api.cpp, libdrm + libudev) and a scripted fake (tests/fakes/fake_drm.*) that plays
// recorded boards, so card selection, DRM master, framebuffers, paced flips and hotplug are
// tested without a display. Values are our own types, so neither this header nor the fake
// needs libdrm's headers. Calls that fail return the errno (0 on success), as libdrm does.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct gbm_bo;

namespace skin {

// drm_fourcc.h's DRM_FORMAT_MOD_INVALID / _LINEAR, and fourcc('X','R','2','4').
constexpr std::uint64_t kDrmFormatModInvalid = 0x00ffffffffffffffull;
constexpr std::uint64_t kDrmFormatModLinear = 0;
constexpr std::uint32_t kDrmFormatXrgb8888 = 0x34325258u;

struct DrmModeInfo {
  int width = 0;
  int height = 0;
  int refresh_hz = 0;
  bool preferred = false;
  std::string name;  // "1920x1080"
  // The kernel's drmModeModeInfo, kept whole so SetCrtc gets exactly what the connector sent.
  std::vector<std::uint8_t> raw;
};

struct DrmConnectorInfo {
  std::uint32_t id = 0;
  std::string name;  // "HDMI-A-1": type name + "-" + type id, as the kernel's sysfs spells it
  bool connected = false;
  std::vector<DrmModeInfo> modes;
  std::uint32_t encoder_id = 0;  // the encoder driving it now; 0: none
  std::vector<std::uint32_t> encoders;
};

struct DrmEncoderInfo {
  std::uint32_t id = 0;
  std::uint32_t crtc_id = 0;         // the CRTC it drives now; 0: none
  std::uint32_t possible_crtcs = 0;  // bit i: resources.crtcs[i]
};

struct DrmResources {
  std::vector<std::uint32_t> crtcs;
  std::vector<std::uint32_t> connectors;
};

// What a CRTC showed before we took it (restored on exit, so the console comes back).
struct DrmCrtcState {
  std::uint32_t crtc_id = 0;
  std::uint32_t fb_id = 0;
  std::uint32_t x = 0, y = 0;
  bool mode_valid = false;
  DrmModeInfo mode;
};

// One scanout buffer as GBM allocated it: up to four planes, and the layout modifier.
struct DrmBufferInfo {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t format = kDrmFormatXrgb8888;
  std::uint64_t modifier = kDrmFormatModInvalid;
  int planes = 1;
  std::uint32_t handles[4] = {0, 0, 0, 0};
  std::uint32_t strides[4] = {0, 0, 0, 0};
  std::uint32_t offsets[4] = {0, 0, 0, 0};
};

// A vblank or a completed flip: the CRTC's vblank counter and the kernel's timestamp.
struct DrmVblank {
  std::uint64_t sequence = 0;
  std::int64_t time_us = 0;
};

class DrmApi {
 public:
  virtual ~DrmApi() = default;

  // Primary nodes (/dev/dri/cardN) from drmGetDevices2, in the kernel's order; an errno when
  // the enumeration itself fails (ENOENT: no /dev/dri at all).
  virtual int primaryNodes(std::vector<std::string>* paths) = 0;
  virtual int open(const std::string& path, int* fd) = 0;  // O_RDWR | O_CLOEXEC
  virtual void close(int fd) = 0;
  virtual std::string driverName(int fd) = 0;  // drmGetVersion()->name; "" unknown
  virtual bool isMaster(int fd) = 0;           // drmIsMaster
  virtual int setMaster(int fd) = 0;           // drmSetMaster
  // drmModeGetResources; nullopt for a render-only node (no KMS).
  virtual std::optional<DrmResources> resources(int fd) = 0;
  // drmModeGetConnector (probe = true: asks the display again, slow) or
  // drmModeGetConnectorCurrent (probe = false: what the kernel last saw).
  virtual std::optional<DrmConnectorInfo> connector(int fd, std::uint32_t id, bool probe) = 0;
  virtual std::optional<DrmEncoderInfo> encoder(int fd, std::uint32_t id) = 0;
  virtual std::optional<DrmCrtcState> crtc(int fd, std::uint32_t id) = 0;
  virtual int setCrtc(int fd, std::uint32_t crtc_id, std::uint32_t fb_id,
                      std::uint32_t connector_id, const DrmModeInfo* mode) = 0;
  virtual int addFramebufferWithModifiers(int fd, const DrmBufferInfo& buffer,
                                          std::uint32_t* fb_id) = 0;  // drmModeAddFB2WithModifiers
  virtual int addFramebuffer2(int fd, const DrmBufferInfo& buffer,
                              std::uint32_t* fb_id) = 0;  // drmModeAddFB2, no modifier
  virtual int addFramebufferLegacy(int fd, const DrmBufferInfo& buffer,
                                   std::uint32_t* fb_id) = 0;  // drmModeAddFB, depth 24 bpp 32
  virtual void removeFramebuffer(int fd, std::uint32_t fb_id) = 0;
  virtual int pageFlip(int fd, std::uint32_t crtc_id, std::uint32_t fb_id) = 0;  // with event
  // Waits up to timeout_ms for the flip event (drmHandleEvent); ETIMEDOUT when none came.
  virtual int waitFlip(int fd, int timeout_ms, DrmVblank* flip) = 0;
  // drmWaitVBlank: the CRTC (by its index in resources.crtcs) reaches vblank `sequence`
  // (absolute); sequence 0 only reads the current counter.
  virtual int waitVblank(int fd, int crtc_index, std::uint64_t sequence, DrmVblank* now) = 0;

  // Hotplug: true when the kernel reported a DRM change (udev) within timeout_ms; without udev
  // it sleeps timeout_ms and returns true (the caller re-probes on a timer).
  virtual bool waitHotplug(int timeout_ms) = 0;
  virtual bool hotplugByEvents() const = 0;  // udev events, not a timer
  virtual std::int64_t nowUs() = 0;          // a monotonic clock, microseconds
  virtual void sleepMs(int ms) = 0;
  // Names (/proc/PID/comm) of running processes, to name who holds DRM master.
  virtual std::vector<std::string> processNames() = 0;
};

// "EACCES (Permission denied)": the errno by name, then what it means.
inline std::string drmErrnoText(int error) {
  const char* name = strerrordesc_np(error) ? strerrorname_np(error) : nullptr;
  return std::string(name ? name : "errno " + std::to_string(error)) + " (" + std::strerror(error) +
         ")";
}

// The real libdrm/libudev calls; nullptr in a build without libdrm.
std::unique_ptr<DrmApi> createSystemDrmApi();
// A GBM buffer's size, format, modifier and per-plane handles, strides and offsets (drm_api.cpp,
// builds with libgbm only).
DrmBufferInfo describeGbmBuffer(gbm_bo* bo);

}  // namespace skin
