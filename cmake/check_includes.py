#!/usr/bin/env python3
"""Checks that every quoted #include in the layer folders is written from a layer root.

The include roots (CMakeLists.txt, skin_layer) stop a wrong-way include from compiling, but a
quoted include is looked up beside the including file first, so a bare "texture.hpp" or a
relative "../render/x.hpp" would get around them. This refuses both: every quoted include must
be "<layer>/<path>" and name a file that exists in that layer.

    check_includes.py SOURCE_DIR        exit 0 when clean, 1 with one line per offence
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
# Layer name -> folder, relative to the source root.
LAYERS = {name: os.path.join("src", name) for name in (
    "base", "gl", "scene", "config", "control", "passes", "render", "reference", "setup",
    "kiosk", "bench", "selftest", "api", "app")}
LAYERS["platform"] = "platform"
LAYERS["skin"] = os.path.join("include", "skin")  # the public headers, "skin/skin.hpp"
# Written by CMake into the build tree (cmake/skin_library.cmake, cmake/packaging.cmake).
GENERATED = {"skin/version.hpp", "config/board_data_dir.hpp"}


def offences(root: str):
    for layer_dir in sorted(set(LAYERS.values())):
        for folder, _, files in os.walk(os.path.join(root, layer_dir)):
            for name in sorted(files):
                if not name.endswith((".cpp", ".hpp", ".h")):
                    continue
                path = os.path.join(folder, name)
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, start=1):
                        match = INCLUDE.match(line)
                        if not match:
                            continue
                        included = match.group(1)
                        where = f"{os.path.relpath(path, root)}:{number}"
                        layer = included.split("/", 1)[0]
                        if ".." in included.split("/") or layer not in LAYERS or "/" not in included:
                            yield f'{where}: #include "{included}" is not written from a layer root'
                        elif included in GENERATED:
                            continue
                        elif not os.path.isfile(os.path.join(root, LAYERS[layer],
                                                              included.split("/", 1)[1])):
                            yield f'{where}: #include "{included}" names no file of layer {layer}'


def main() -> int:
    found = list(offences(sys.argv[1]))
    for line in found:
        print(line)
    print(f"check_includes: {len(found)} include(s) not written from a layer root")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
