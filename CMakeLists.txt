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
pkg_check_modules(GPIOD IMPORTED_TARGET libgpiod<2)
pkg_check_modules(DRM IMPORTED_TARGET libdrm)
pkg_check_modules(GBM IMPORTED_TARGET gbm)
if(SKIN_WITH_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
if(OSMESA_FOUND)
  message(STATUS "skin-es: OSMesa ${OSMESA_VERSION} found: building the OSMesa fallback platform")
else()
  message(STATUS "skin-es: OSMesa not found (Mesa removed it in 25.1): building EGL only")
endif()

set(SKIN_WARNINGS -Wall -Wextra -Wpedantic)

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

# --- Libraries, one per concern -------------------------------------------------------------
file(GLOB SKIN_SCENE_SRC CONFIGURE_DEPENDS src/scene/*.cpp)
add_library(skin_scene STATIC ${SKIN_SCENE_SRC})
target_include_directories(skin_scene PUBLIC src)
target_link_libraries(skin_scene PUBLIC glm::glm TinyGLTF::TinyGLTF PkgConfig::STB nlohmann_json::nlohmann_json)
target_compile_options(skin_scene PRIVATE ${SKIN_WARNINGS})

# Board configs and quality presets (JSON, nlohmann-json); no GL.
# The shipped board_configs/*.json are embedded so `--board NAME` works from any folder.
file(GLOB SKIN_CONFIG_SRC CONFIGURE_DEPENDS src/config/*.cpp)
file(GLOB SKIN_BOARD_CONFIGS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/board_configs/*.json)
set(SKIN_BOARD_CONFIG_CPP ${CMAKE_BINARY_DIR}/generated/embedded_board_configs.cpp)
add_custom_command(
  OUTPUT ${SKIN_BOARD_CONFIG_CPP}
  COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/cmake/embed_board_configs.py
          ${SKIN_BOARD_CONFIG_CPP} ${SKIN_BOARD_CONFIGS}
  DEPENDS ${SKIN_BOARD_CONFIGS} ${CMAKE_SOURCE_DIR}/cmake/embed_board_configs.py
  COMMENT "Embedding board_configs/ into the binary"
  VERBATIM)
add_library(skin_config STATIC ${SKIN_CONFIG_SRC} src/render/render_settings.cpp
                               ${SKIN_BOARD_CONFIG_CPP})
target_include_directories(skin_config PUBLIC src)
target_link_libraries(skin_config PUBLIC glm::glm nlohmann_json::nlohmann_json)
target_compile_options(skin_config PRIVATE ${SKIN_WARNINGS})

# Headless GL contexts: EGL (surfaceless / device / default display) and OSMesa.
set(SKIN_PLATFORM_SRC platform/gl_context.cpp platform/egl_context.cpp)
if(OSMESA_FOUND)
  list(APPEND SKIN_PLATFORM_SRC platform/osmesa_context.cpp)
endif()
add_library(skin_platform STATIC ${SKIN_PLATFORM_SRC})
target_include_directories(skin_platform PUBLIC platform src)
target_link_libraries(skin_platform PUBLIC skin_glad PkgConfig::EGL ${CMAKE_DL_LIBS})
if(OSMESA_FOUND)
  target_link_libraries(skin_platform PUBLIC PkgConfig::OSMESA)
  target_compile_definitions(skin_platform PUBLIC SKIN_HAVE_OSMESA=1)
endif()
target_compile_options(skin_platform PRIVATE ${SKIN_WARNINGS})

# The kiosk's display output: EGL on GBM with DRM/KMS (kmscube's way) when libdrm and libgbm are
# found, else a stub whose --output kms says the build has none.
if(DRM_FOUND AND GBM_FOUND)
  add_library(skin_kms STATIC platform/kms_output.cpp)
  target_link_libraries(skin_kms PUBLIC skin_platform PkgConfig::DRM PkgConfig::GBM)
else()
  message(STATUS "skin-es: libdrm/libgbm not found: no KMS output for the kiosk")
  add_library(skin_kms STATIC platform/no_kms_output.cpp)
  target_link_libraries(skin_kms PUBLIC skin_platform)
endif()
target_compile_options(skin_kms PRIVATE ${SKIN_WARNINGS})

# GL wrappers, passes, the frame plan and the renderer that runs it.
file(GLOB SKIN_RENDER_SRC CONFIGURE_DEPENDS src/gl/*.cpp src/passes/*.cpp src/render/*.cpp)
list(REMOVE_ITEM SKIN_RENDER_SRC ${CMAKE_SOURCE_DIR}/src/render/render_settings.cpp)
add_library(skin_render STATIC ${SKIN_RENDER_SRC} ${SKIN_SHADER_CPP})
target_include_directories(skin_render PUBLIC src)
target_link_libraries(skin_render PUBLIC skin_scene skin_config skin_platform skin_glad glm::glm
                                         PkgConfig::STB Threads::Threads)
target_compile_options(skin_render PRIVATE ${SKIN_WARNINGS})

# The GPIO quality switch (libgpiod 1.6 backend, or a stub saying it was built without) and the
# CPU reference renderer live in their own folders.
if(EXISTS ${CMAKE_SOURCE_DIR}/platform/gpio/CMakeLists.txt)
  add_subdirectory(platform/gpio)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/src/reference/CMakeLists.txt)
  add_subdirectory(src/reference)
endif()

# --- The command-line tool ------------------------------------------------------------------
file(GLOB SKIN_APP_SRC CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(skinrender ${SKIN_APP_SRC})
target_link_libraries(skinrender PRIVATE skin_render CLI11::CLI11 skin_gpio skin_kms)
if(TARGET skin_reference)
  target_link_libraries(skinrender PRIVATE skin_reference)
endif()
target_compile_options(skinrender PRIVATE ${SKIN_WARNINGS})

if(SKIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
