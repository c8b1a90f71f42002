#!/usr/bin/env bash
# Compiles the library part of upstream libgpiod 2.2.4 (../shared/vendor/libgpiod-2.2.4,
# LGPL-2.1-or-later) into a private PREFIX: lib/libgpiod.so (soname libgpiod.so.3, as Debian 13's
# libgpiod3), include/gpiod.h and lib/pkgconfig/libgpiod.pc. CI builds its second tree against it
# (scripts/test_gpiod2.sh); nothing of it goes into the project or is installed. cc only, offline.
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "usage: $0 PREFIX" >&2
  exit 2
fi
src="$(cd "$(dirname "$0")/../.." && pwd)/shared/vendor/libgpiod-2.2.4"
if [ ! -f "$src/include/gpiod.h" ] || [ ! -f "$src/configure.ac" ]; then
  echo "build_vendor_gpiod2.sh: libgpiod 2.2.4 sources not found at $src" >&2
  exit 1
fi
prefix=$(mkdir -p "$1" && cd "$1" && pwd)

# The version and the libtool ABI (current:revision:age) from upstream's configure.ac, so the
# soname is the one a distribution's build gets: libgpiod.so.(current-age).age.revision.
version=$(sed -n 's/^AC_INIT(\[libgpiod\], \[\([0-9.]*\)\].*/\1/p' "$src/configure.ac")
abi=$(sed -n 's/^AC_SUBST(ABI_VERSION, \[\([0-9.]*\)\])/\1/p' "$src/configure.ac")
if [ -z "$version" ] || [ -z "$abi" ]; then
  echo "build_vendor_gpiod2.sh: no version or ABI_VERSION in $src/configure.ac" >&2
  exit 1
fi
IFS=. read -r current revision age <<<"$abi"
soname_major=$((current - age))
real_name="libgpiod.so.$soname_major.$age.$revision"

mkdir -p "$prefix/lib/pkgconfig" "$prefix/include"
# Each output replaces the old one only when it differs, so a second run relinks nothing.
install_if_changed() {
  if cmp -s "$1" "$2"; then rm -f "$1"; else mv -f "$1" "$2"; fi
}
# What upstream's config.h gives the sources: _GNU_SOURCE and the version string; its
# GPIOD_API marks the exported symbols, so everything else is hidden as in a libtool build.
cc -std=gnu11 -O2 -g -fPIC -shared -fvisibility=hidden -D_GNU_SOURCE \
  -DGPIOD_VERSION_STR="\"$version\"" -I"$src/include" -I"$src/lib" \
  -Wl,-soname,"libgpiod.so.$soname_major" -o "$prefix/lib/$real_name.new" "$src"/lib/*.c
install_if_changed "$prefix/lib/$real_name.new" "$prefix/lib/$real_name"
ln -sfn "$real_name" "$prefix/lib/libgpiod.so.$soname_major"
ln -sfn "$real_name" "$prefix/lib/libgpiod.so"
cp -f "$src/include/gpiod.h" "$prefix/include/gpiod.h.new"
install_if_changed "$prefix/include/gpiod.h.new" "$prefix/include/gpiod.h"
cat >"$prefix/lib/pkgconfig/libgpiod.pc.new" <<EOF
prefix=$prefix
exec_prefix=\${prefix}
libdir=\${exec_prefix}/lib
includedir=\${prefix}/include

Name: libgpiod
Description: Library for interacting with Linux's GPIO character device (built from ../shared/vendor)
URL: https://git.kernel.org/pub/scm/libs/libgpiod/libgpiod.git/
Version: $version
Libs: -L\${libdir} -lgpiod
Cflags: -I\${includedir}
EOF
install_if_changed "$prefix/lib/pkgconfig/libgpiod.pc.new" "$prefix/lib/pkgconfig/libgpiod.pc"
echo "libgpiod $version (libgpiod.so.$soname_major) built into $prefix"
