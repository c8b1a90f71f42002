cmake_minimum_required(VERSION 3.22)
project(skin-es VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(SKIN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SKIN_BUILD_TESTS "Build the test suite" ON)
option(SKIN_WITH_OSMESA "Build the OSMesa fallback platform when OSMesa is found" ON)

if(SKIN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# libgpiod for the GPIO quality switch. 1.6 (Debian 12) and 2.x (Debian 13, libgpiod3) share the
# header and library name but not the API, so a build links one: AUTO takes the version
# pkg-config finds, 1 or 2 require that one (platform/gpio/CMakeLists.txt picks the backend).
set(SKIN_GPIOD_API AUTO CACHE STRING "libgpiod API of the quality switch: AUTO, 1 or 2")
set_property(CACHE SKIN_GPIOD_API PROPERTY STRINGS AUTO 1 2)
if(SKIN_GPIOD_API STREQUAL "AUTO")
  pkg_check_modules(GPIOD IMPORTED_TARGET libgpiod)
elseif(SKIN_GPIOD_API STREQUAL "1")
  pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod<2)
elseif(SKIN_GPIOD_API STREQUAL "2")
  pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod>=2)
else()
  message(FATAL_ERROR "SKIN_GPIOD_API is '${SKIN_GPIOD_API}'; use AUTO, 1 or 2")
endif()
# The KMS output: libdrm 2.4.112 is the first with drmModeGetConnectorTypeName (Debian 12 has
# 2.4.114); libudev (optional) wakes the wait for a display on hotplug instead of a timer.
pkg_check_modules(DRM IMPORTED_TARGET libdrm>=2.4.112)
pkg_check_modules(GBM IMPORTED_TARGET gbm)
pkg_check_modules(UDEV IMPORTED_TARGET libudev)
if(SKIN_WITH_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
if(OSMESA_FOUND)
  message(STATUS "skin-es: OSMesa ${OSMESA_VERSION} found: building the OSMesa fallback platform")
else()
  message(STATUS "skin-es: OSMesa not found (Mesa removed it in 25.1): building EGL only")
endif()

set(SKIN_WARNINGS -Wall -Wextra -Wpedantic)
# Hidden by default: only include/skin/'s SKIN_API names are exported from the library
# (cmake/skin_library.cmake); PIC everywhere, so the layers can go into libskin-es.so too.
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC makes inline variables STB_GNU_UNIQUE, a binding objcopy --localize-hidden leaves global.
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-gnu-unique>)
endif()

# --- GL loader: generated at build time by Debian's python3-glad, offline -------------------
find_program(GLAD_EXECUTABLE glad REQUIRED)
set(GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
set(GLAD_EXTENSIONS
    GL_EXT_disjoint_timer_query,GL_EXT_color_buffer_half_float,GL_EXT_color_buffer_float,GL_KHR_robustness,GL_EXT_robustness,GL_KHR_debug,GL_OES_texture_float_linear,GL_OES_texture_half_float_linear)
add_custom_command(
  OUTPUT ${GLAD_DIR}/src/gles2.c ${GLAD_DIR}/include/glad/gles2.h
  COMMAND ${GLAD_EXECUTABLE} --api gles2=3.0 --extensions ${GLAD_EXTENSIONS} --out-path ${GLAD_DIR}
          --reproducible --quiet c
  COMMENT "Generating the GLES 3.0 loader with glad"
  VERBATIM)
add_library(skin_glad STATIC ${GLAD_DIR}/src/gles2.c)
target_include_directories(skin_glad SYSTEM PUBLIC ${GLAD_DIR}/include)
set_target_properties(skin_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- Shaders: shaders_es/*.vert|*.frag embedded into the binary ----------------------------
file(GLOB SKIN_SHADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders_es/*.vert
     ${CMAKE_SOURCE_DIR}/shaders_es/*.frag)
file(GLOB SKIN_SHADER_INCLUDES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders_es/*.glsl)
set(SKIN_SHADER_CPP ${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${SKIN_SHADER_CPP}
  COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.py ${SKIN_SHADER_CPP}
          ${SKIN_SHADERS}
  DEPENDS ${SKIN_SHADERS} ${SKIN_SHADER_INCLUDES} ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.py
  COMMENT "Embedding shaders_es/ into the binary"
  VERBATIM)

# --- Layers: one static library per folder ---------------------------------------------------
# Each layer exports an include root of its own that holds only its folder (a link in the build
# tree: include_roots/<layer>/<layer> -> the folder), and links only the layers below it. A
# header of a layer that is not a dependency is therefore not on the include path: a wrong-way
# include does not compile (tests/layering/ checks that it does not). Includes are written from
# the layer root, "platform/gl_context.hpp". The order (README, Layout):
#   base, gl -> (nothing of ours)       scene -> base          config -> scene
#   platform -> gl                      control -> platform, config
#   passes -> gl, scene, config         render -> passes       reference -> scene, config
#   setup -> control, platform, config, gl, scene
#   kiosk, bench -> setup, render (+ reference for bench)      app (skinrender) -> anything
set(SKIN_INCLUDE_ROOTS ${CMAKE_BINARY_DIR}/include_roots)
function(skin_layer_root target folder)
  get_filename_component(layer ${folder} NAME)
  set(root ${SKIN_INCLUDE_ROOTS}/${layer})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${folder} ${root}/${layer} SYMBOLIC)
  target_include_directories(${target} PUBLIC ${root})
endfunction()

# skin_layer(TARGET FOLDER [SOURCES extra...] [DEPS targets...]): the folder's *.cpp (recursive)
# as a static library with the folder's include root and the given dependencies.
function(skin_layer target folder)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cpp)
  add_library(${target} STATIC ${sources} ${L_SOURCES})
  skin_layer_root(${target} ${folder})
  target_link_libraries(${target} PUBLIC ${L_DEPS})
  target_compile_options(${target} PRIVATE ${SKIN_WARNINGS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# base: image files (PNG via Debian's stb), the CPU tone map and sRGB.
skin_layer(skin_base src/base DEPS PkgConfig::STB)

# gl: RAII wrappers, capabilities, programs; the embedded shaders are its data.
skin_layer(skin_gl src/gl SOURCES ${SKIN_SHADER_CPP} DEPS skin_glad glm::glm)

# scene: meshes, the built-in head, glTF loading (tinygltf) and writing.
skin_layer(skin_scene src/scene DEPS skin_base glm::glm TinyGLTF::TinyGLTF
                                     nlohmann_json::nlohmann_json)

# config: board files, quality presets and RenderSettings. The shipped board_configs/*.json are
# embedded so `--board NAME` works from any folder.
file(GLOB SKIN_BOARD_CONFIGS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/board_configs/*.json)
set(SKIN_BOARD_CONFIG_CPP ${CMAKE_BINARY_DIR}/generated/embedded_board_configs.cpp)
add_custom_command(
  OUTPUT ${SKIN_BOARD_CONFIG_CPP}
  COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/cmake/embed_board_configs.py
          ${SKIN_BOARD_CONFIG_CPP} ${SKIN_BOARD_CONFIGS}
  DEPENDS ${SKIN_BOARD_CONFIGS} ${CMAKE_SOURCE_DIR}/cmake/embed_board_configs.py
  COMMENT "Embedding board_configs/ into the binary"
  VERBATIM)
skin_layer(skin_config src/config SOURCES ${SKIN_BOARD_CONFIG_CPP}
           DEPS skin_scene glm::glm nlohmann_json::nlohmann_json)

# platform: headless GL contexts (EGL surfaceless / device / default display, OSMesa), the KMS
# output and GPIO line reading (platform/gpio). It knows nothing of boards or presets.
set(SKIN_PLATFORM_SRC platform/gl_context.cpp platform/egl_context.cpp)
if(OSMESA_FOUND)
  list(APPEND SKIN_PLATFORM_SRC platform/osmesa_context.cpp)
endif()
add_library(skin_platform STATIC ${SKIN_PLATFORM_SRC})
skin_layer_root(skin_platform platform)
target_link_libraries(skin_platform PUBLIC skin_gl skin_glad PkgConfig::EGL ${CMAKE_DL_LIBS})
if(OSMESA_FOUND)
  target_link_libraries(skin_platform PUBLIC PkgConfig::OSMESA)
  target_compile_definitions(skin_platform PUBLIC SKIN_HAVE_OSMESA=1)
endif()
target_compile_options(skin_platform PRIVATE ${SKIN_WARNINGS})

# The kiosk's display output: EGL on GBM with DRM/KMS (kmscube's way) when libdrm and libgbm are
# found, else a stub whose --output kms says the build has none. Card selection, DRM master,
# framebuffers, pacing and hotplug (kms_card, kms_scanout) are logic over the DrmApi seam and
# always built, so the fake-DRM tests run in every tree; drm_api.cpp is the one file with the
# libdrm/GBM/udev calls. systemd_notify speaks sd_notify's socket protocol (no libsystemd).
add_library(skin_kms STATIC platform/kms_card.cpp platform/kms_scanout.cpp
                            platform/systemd_notify.cpp)
target_link_libraries(skin_kms PUBLIC skin_platform)
if(DRM_FOUND AND GBM_FOUND)
  message(STATUS "skin-es: libdrm ${DRM_VERSION}, gbm ${GBM_VERSION}: building the KMS output")
  target_sources(skin_kms PRIVATE platform/kms_output.cpp platform/drm_api.cpp)
  target_link_libraries(skin_kms PRIVATE PkgConfig::DRM PkgConfig::GBM)
  if(UDEV_FOUND)
    target_link_libraries(skin_kms PRIVATE PkgConfig::UDEV)
    target_compile_definitions(skin_kms PRIVATE SKIN_HAVE_UDEV=1)
  else()
    message(STATUS "skin-es: libudev not found: the kiosk re-probes for a display every second")
  endif()
else()
  message(STATUS "skin-es: libdrm >= 2.4.112 / libgbm not found: no KMS output for the kiosk")
  target_sources(skin_kms PRIVATE platform/no_kms_output.cpp)
endif()
target_compile_options(skin_kms PRIVATE ${SKIN_WARNINGS})

# GPIO line reading: the interface (skin_gpio_lines, no libgpiod) and the system's source
# (skin_gpio_system: libgpiod 1.6 or 2.x, or a stub saying the build has none).
add_subdirectory(platform/gpio)

# control: the quality switch (wiring -> line request, debounce, preset selection, faults).
skin_layer(skin_control src/control DEPS skin_config skin_gpio_lines)

# passes: one file per pass, shaders beside them by name in shaders_es/.
skin_layer(skin_passes src/passes DEPS skin_gl skin_scene skin_config glm::glm)

# render: the frame plan and the renderer that runs it.
skin_layer(skin_render src/render DEPS skin_passes Threads::Threads)

# reference: the CPU ground-truth renderer and the image metrics; no GL.
skin_layer(skin_reference src/reference DEPS skin_scene skin_config glm::glm Threads::Threads)
# Its result cache is keyed by a SHA-256 of its sources (no hand-bumped version): editing any of
# them re-runs configure (CMAKE_CONFIGURE_DEPENDS), which rewrites the digest's header when it
# changed. Only reference_renderer.cpp includes it (a per-source COMPILE_DEFINITIONS would sit
# in the layer's flags.make, on which the Makefile generator makes every object depend).
file(GLOB SKIN_REFERENCE_HASHED_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/reference/*.hpp
     ${CMAKE_SOURCE_DIR}/src/reference/*.cpp)
list(APPEND SKIN_REFERENCE_HASHED_SOURCES ${CMAKE_SOURCE_DIR}/src/scene/skin_profile.hpp
     ${CMAKE_SOURCE_DIR}/src/base/tone_map.hpp)
list(SORT SKIN_REFERENCE_HASHED_SOURCES)
set(skin_reference_digests "")
foreach(source IN LISTS SKIN_REFERENCE_HASHED_SOURCES)
  file(SHA256 ${source} digest)
  file(RELATIVE_PATH name ${CMAKE_SOURCE_DIR} ${source})
  string(APPEND skin_reference_digests "${name} ${digest}\n")
endforeach()
string(SHA256 SKIN_REFERENCE_SOURCE_SHA256 "${skin_reference_digests}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SKIN_REFERENCE_HASHED_SOURCES})
set(skin_reference_generated ${CMAKE_BINARY_DIR}/generated/skin_reference)
file(CONFIGURE OUTPUT ${skin_reference_generated}/reference_source_sha256.hpp
     CONTENT "// Generated by CMake: SHA-256 of the reference's sources.\n#pragma once\n#define SKIN_REFERENCE_SOURCE_SHA256 \"@SKIN_REFERENCE_SOURCE_SHA256@\"\n"
     @ONLY)
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/reference/reference_renderer.cpp PROPERTIES
  INCLUDE_DIRECTORIES ${skin_reference_generated})

# setup: from board + preset + switch + options + live GPU limits to what the renderer gets.
skin_layer(skin_setup src/setup DEPS skin_control skin_gpio_system skin_platform skin_config
                                     skin_gl skin_scene)

# kiosk: the long-running display loop; bench: the speed/accuracy sweep and its plots.
skin_layer(skin_kiosk src/kiosk DEPS skin_setup skin_render skin_kms nlohmann_json::nlohmann_json)
skin_layer(skin_bench src/bench DEPS skin_setup skin_render skin_reference)
skin_layer(skin_selftest src/selftest DEPS skin_setup skin_render skin_reference)

# Every header compiles on its own with only its layer's include path: it is self-contained, and
# a wrong-way include in a header that only upper layers include (which their builds would not
# notice) fails here. One generated one-line source per header, in the normal build only.
option(SKIN_CHECK_HEADERS "Compile each layer's headers on their own" ON)
function(skin_check_headers target folder)
  get_filename_component(parent ${CMAKE_SOURCE_DIR}/${folder} DIRECTORY)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.hpp)
  set(sources)
  foreach(header ${headers})
    file(RELATIVE_PATH included ${parent} ${header})
    string(MAKE_C_IDENTIFIER ${included} id)
    set(source ${CMAKE_BINARY_DIR}/header_checks/${id}.cpp)
    file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${included}\"\n")
    list(APPEND sources ${source})
  endforeach()
  add_library(${target}_headers OBJECT ${sources})
  target_link_libraries(${target}_headers PRIVATE ${target})
  target_compile_options(${target}_headers PRIVATE ${SKIN_WARNINGS})
endfunction()
if(SKIN_CHECK_HEADERS AND NOT SKIN_SANITIZE)
  foreach(layer base gl scene config control passes render reference setup kiosk bench selftest)
    skin_check_headers(skin_${layer} src/${layer})
  endforeach()
  skin_check_headers(skin_kms platform)
endif()

# --- The command-line tool ------------------------------------------------------------------
file(GLOB SKIN_APP_SRC CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(skinrender ${SKIN_APP_SRC})
skin_layer_root(skinrender src/app)
target_link_libraries(skinrender PRIVATE skin_kiosk skin_bench skin_selftest skin_setup skin_render
                                         skin_reference CLI11::CLI11)
target_compile_options(skinrender PRIVATE ${SKIN_WARNINGS})

# The library a host program embeds (include/skin/, src/api), its install and package files.
include(cmake/skin_library.cmake)

if(SKIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
include(cmake/packaging.cmake)
