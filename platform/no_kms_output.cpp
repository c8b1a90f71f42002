// The build found no libdrm/libgbm: the kiosk's --output kms says so.
#include "platform/drm_api.hpp"
#include "platform/kms_output.hpp"

namespace skin {

bool kmsAvailable() {
  return false;
}

std::unique_ptr<DrmApi> createSystemDrmApi() {
  return nullptr;
}

std::unique_ptr<KmsOutput> createKmsOutput(const KmsOutputSpec&, std::vector<std::string>*,
                                           const std::function<void(const std::string&)>&) {
  throw KmsUnavailableError(
      "--output kms: this build has no KMS/GBM output (libdrm-dev >= 2.4.112 and libgbm-dev were "
      "not found at build time)");
}

}  // namespace skin
