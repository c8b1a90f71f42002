# Cross build for arm64 boards (Raspberry Pi 4/5, RK3588, i.MX 8M Plus, Jetson Orin Nano) on a
# Debian 12 amd64 machine with multiarch: crossbuild-essential-arm64 and the project's
# ":arm64" -dev packages (scripts/cross_test.sh arm64 installs them). Tests run under
# qemu-aarch64-static, which CMake calls for test discovery and ctest (no binfmt needed).
set(SKIN_CROSS_TRIPLET aarch64-linux-gnu)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(SKIN_CROSS_QEMU qemu-aarch64-static)
include(${CMAKE_CURRENT_LIST_DIR}/debian_multiarch.cmake)
