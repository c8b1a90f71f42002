#!/usr/bin/env python3
"""Checks what libskin-es exports (include/skin/export.hpp, cmake/skin_library.cmake).

Fails when the library defines a global symbol of a GL loader or of GL/EGL/OSMesa itself (a host
with its own glad, or one linking libGLESv2, would clash with it), when a defined global symbol
is neither skin::api nor the C++ runtime's weak template/inline copies, or when an internal
skin:: symbol is left undefined (a layer missing from the relocatable link). Prints what it saw.
"""
import argparse
import re
import subprocess
import sys

CLASHING = re.compile(r"^(glad_|GLAD_|gl[A-Z]|egl[A-Z]|OSMesa|gpiod_)")
API = re.compile(r"^_ZN(K)?4skin3api|^_ZT[ISV]N4skin3api")  # functions, typeinfo/vtables


def symbols(nm, path, extra):
    out = subprocess.run([nm, "-g", "--format=posix", *extra, path], check=True,
                         capture_output=True, text=True).stdout
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and not parts[0].endswith(":"):
            yield parts[0], parts[1]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--nm", default="nm")
    parser.add_argument("library")
    args = parser.parse_args()
    dynamic = [] if args.library.endswith(".a") else ["-D"]
    defined_global, weak, undefined = [], [], []
    for name, kind in symbols(args.nm, args.library, dynamic):
        if kind == "U":
            undefined.append(name)
        elif kind in "VWvwu":
            weak.append(name)
        elif kind.isupper():
            defined_global.append(name)
    problems = []
    for name in defined_global + weak:
        if CLASHING.match(name):
            problems.append(f"exports {name}: would clash with a host's loader or GL library")
    for name in defined_global:
        if not API.match(name) and not CLASHING.match(name):
            problems.append(f"exports {name}: not part of skin::api")
    for name in weak:  # inline functions and variables of our own are hidden, so local
        if re.match(r"^_ZN(K)?4skin", name) and not API.match(name):
            problems.append(f"exports {name} (weak): an internal symbol left global")
    for name in undefined:
        if name.startswith("_ZN4skin") or name.startswith("_ZNK4skin"):
            problems.append(f"leaves {name} undefined: a layer is missing from the link")
    api = [n for n in defined_global if API.match(n)]
    print(f"{args.library}: {len(api)} skin::api symbols exported, {len(weak)} weak C++ "
          f"runtime copies, {len(undefined)} undefined (system libraries)")
    if not api:
        problems.append("exports no skin::api symbol at all")
    for p in problems[:40]:
        print("FAIL:", p)
    if len(problems) > 40:
        print(f"... and {len(problems) - 40} more")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
