find_package(GTest REQUIRED)
include(GoogleTest)

# Cross builds (cmake/toolchains/): tests that run skinrender as a child exec it from inside
# the emulated test, where the kernel cannot start a foreign binary without binfmt_misc, so they
# get a host script that runs it under the same emulator. Each test also gets its target's name
# as a label, so scripts/cross_test.sh picks test binaries with ctest -L.
set(SKIN_TEST_SKINRENDER_EXE $<TARGET_FILE:skinrender>)
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " skin_emulator_command)
  set(SKIN_TEST_SKINRENDER_EXE ${CMAKE_BINARY_DIR}/skinrender-emulated)
  file(GENERATE OUTPUT ${SKIN_TEST_SKINRENDER_EXE}
       CONTENT "#!/bin/sh\nexec ${skin_emulator_command} $<TARGET_FILE:skinrender> \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
endif()

# Tests see only the boards built into the binaries (and the folders a test names itself), not
# /etc/skin-es/boards or an installed data folder this machine may have: a site's edited rpi5.json
# must not change what the suite checks. Tests of the search itself set or unset the variable.
set(SKIN_TEST_BOARD_PATH "SKIN_BOARD_PATH=set:")

# skin_add_test(NAME SOURCES ... LIBS ... [GL])
# GL tests run once per headless platform: EGL always, OSMesa when it was built. The platform
# reaches the test through SKIN_TEST_PLATFORM (see gl_test_env.hpp).
function(skin_add_test name)
  cmake_parse_arguments(T "GL" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  if(T_GL)
    target_link_libraries(${name} PRIVATE skin_platform)  # gl_test_env.hpp opens the context
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${SKIN_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    SKIN_SHARED_ASSETS="${CMAKE_SOURCE_DIR}/../shared/assets"
    SKIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SKINRENDER_EXE="${SKIN_TEST_SKINRENDER_EXE}")
  set(cross_labels)
  if(CMAKE_CROSSCOMPILING)
    set(cross_labels LABELS ${name})
  endif()
  if(T_GL)
    set(platforms egl)
    if(OSMESA_FOUND)
      list(APPEND platforms osmesa)
    endif()
    foreach(p ${platforms})
      gtest_discover_tests(${name} TEST_PREFIX "${p}." PROPERTIES ENVIRONMENT
                           "SKIN_TEST_PLATFORM=${p}" ENVIRONMENT_MODIFICATION
                           ${SKIN_TEST_BOARD_PATH} ${cross_labels} DISCOVERY_TIMEOUT 60)
    endforeach()
  else()
    gtest_discover_tests(${name} PROPERTIES ENVIRONMENT_MODIFICATION ${SKIN_TEST_BOARD_PATH}
                         ${cross_labels} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Each concern keeps its own list of tests in a fragment beside this file.
file(GLOB SKIN_TEST_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${SKIN_TEST_FRAGMENTS})
  include(${fragment})
endforeach()

# The same for the tests the fragments add with add_test (scripts, child processes), unless a
# test names its own board path.
get_directory_property(skin_plain_tests TESTS)
foreach(t ${skin_plain_tests})
  get_test_property(${t} ENVIRONMENT t_environment)
  if(NOT t_environment MATCHES "SKIN_BOARD_PATH=")
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT_MODIFICATION ${SKIN_TEST_BOARD_PATH})
  endif()
endforeach()
