# The part of a Debian multiarch toolchain that is the same for every target: the including
# file sets SKIN_CROSS_TRIPLET, CMAKE_SYSTEM_PROCESSOR and SKIN_CROSS_QEMU.
#
# Debian puts the target's libraries in the host's own tree (/usr/lib/<triplet>, headers in
# /usr/include and /usr/include/<triplet>), not in a separate sysroot; only the cross compiler's
# libc and libstdc++ live in /usr/<triplet>. So:
# - CMAKE_LIBRARY_ARCHITECTURE makes find_library/find_package look in lib/<triplet> only (never
#   the host's lib/x86_64-linux-gnu), and the host's triplet folders are ignored outright;
# - the find root is /usr/<triplet> with BOTH for libraries, headers and packages (ONLY would
#   hide /usr/lib/<triplet>), NEVER for programs: glad and python3 run on the build machine;
# - pkg-config reads the target's .pc files and the architecture-independent ones only;
# - a library of the wrong architecture cannot slip through anyway: the cross linker refuses
#   it, and scripts/cross_test.sh checks the machine of every ELF it built.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${SKIN_CROSS_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${SKIN_CROSS_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${SKIN_CROSS_TRIPLET})

set(CMAKE_FIND_ROOT_PATH /usr/${SKIN_CROSS_TRIPLET})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
execute_process(COMMAND dpkg-architecture -qDEB_BUILD_MULTIARCH OUTPUT_VARIABLE skin_build_triplet
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT skin_build_triplet)
  set(skin_build_triplet x86_64-linux-gnu)
endif()
list(APPEND CMAKE_IGNORE_PATH /usr/lib/${skin_build_triplet} /lib/${skin_build_triplet}
     /usr/include/${skin_build_triplet} /usr/lib/${skin_build_triplet}/cmake)

set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${SKIN_CROSS_TRIPLET}/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
unset(ENV{PKG_CONFIG_SYSROOT_DIR})

# The target's ld.so and libraries are the multiarch ones (libc6:<arch>, pulled in by the -dev
# packages): /lib/ld-linux-*.so.* and /usr/lib/<triplet>. `-L /usr/<triplet>` would load the
# cross toolchain's ld.so beside the multiarch libc.so.6, two different glibc builds in one
# process; `-L /` pins the prefix against a QEMU_LD_PREFIX in the environment.
find_program(SKIN_CROSS_QEMU_EXECUTABLE ${SKIN_CROSS_QEMU} REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${SKIN_CROSS_QEMU_EXECUTABLE} -L /)
