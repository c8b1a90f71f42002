# A host program that embeds skin-es: built against the installed package, not the source tree.
#   cmake -S examples/embed_head -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.22)
project(embed_head LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(skin-es 0.1 REQUIRED)
find_package(PkgConfig REQUIRED)
# The host's own GL: EGL and libGLESv2 linked directly (the module's loader is private to it).
pkg_check_modules(HOST_GL REQUIRED IMPORTED_TARGET egl glesv2)

add_executable(embed_head main.cpp)
target_link_libraries(embed_head PRIVATE skin-es::skin PkgConfig::HOST_GL)
