# Cross build for 32-bit Raspberry Pi OS (armhf: ARMv7, hard float; size_t is 32 bits) on a
# Debian 12 amd64 machine with multiarch: crossbuild-essential-armhf and the project's ":armhf"
# -dev packages (scripts/cross_test.sh armhf installs them). Tests run under qemu-arm-static,
# which CMake calls for test discovery and ctest (no binfmt needed).
set(SKIN_CROSS_TRIPLET arm-linux-gnueabihf)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(SKIN_CROSS_QEMU qemu-arm-static)
# GCC notes that passing some std::vector iterators changed ABI in GCC 7.1 (-Wpsabi); everything
# here is built by one compiler, so the note says nothing about this build.
set(CMAKE_C_FLAGS_INIT -Wno-psabi)
set(CMAKE_CXX_FLAGS_INIT -Wno-psabi)
include(${CMAKE_CURRENT_LIST_DIR}/debian_multiarch.cmake)
