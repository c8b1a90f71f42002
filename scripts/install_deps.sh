#!/usr/bin/env bash
# Installs the Debian 12 packages skin-es builds and tests with. Nothing else is downloaded:
# the GL loader is generated offline by python3-glad, everything else is a Debian package.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
packages=(
  cmake g++ make pkg-config python3
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri   # EGL + GLES 3, Mesa llvmpipe
  libosmesa6-dev                                        # OSMesa fallback (optional at build)
  libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libcli11-dev
  libgpiod-dev libdrm-dev libgbm-dev                    # libgpiod 1.6 (switch); KMS/GBM kiosk output
  libudev-dev                                           # kiosk: hotplug events (optional at build)
  systemd                                               # systemd-analyze verify of the kiosk unit
  dpkg-dev                                              # cpack -G DEB: dpkg-shlibdeps
  lintian                                               # scripts/package_test.sh checks the .debs
  python3-glad                                          # GL loader generator
  libgtest-dev
  python3-matplotlib python3-numpy                      # scripts/make_readme_pictures.sh
)
if [ "${1:-}" = "--fuzz" ]; then packages+=(clang libclang-rt-14-dev); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install_deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
