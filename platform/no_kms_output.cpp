// The build found no libdrm/libgbm: the kiosk's --output kms says so.
#include "platform/kms_output.hpp"

namespace skin {

bool kmsAvailable() {
  return false;
}

std::unique_ptr<KmsOutput> createKmsOutput(const KmsOutputSpec&, std::vector<std::string>*) {
  throw KmsUnavailableError(
      "--output kms: this build has no KMS/GBM output (libdrm-dev and libgbm-dev were not found "
      "at build time)");
}

}  // namespace skin
