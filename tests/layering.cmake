# The layers keep their order by construction (CMakeLists.txt, skin_layer): a layer's include
# path holds only its own folder and the folders of what it links. These tests show it: each
# case compiles one file inside a layer's usage requirements, as a source of that layer would be
# compiled. A wrong-way include must fail because the header is not found (not for any other
# reason: the message is checked); the control cases, which include only downward, must
# compile, so a broken include set cannot pass the wrong-way cases by accident.
function(skin_layering_case name layer_target header expect)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/layering/${name}.cpp)
  file(CONFIGURE OUTPUT ${source}
       CONTENT "#include \"${header}\"\nint skinLayeringCase_${name}() { return 0; }\n")
  add_library(layering_${name} OBJECT EXCLUDE_FROM_ALL ${source})
  target_link_libraries(layering_${name} PRIVATE ${layer_target})
  add_test(NAME Layering.${name}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_${name})
  # One build of the tree at a time; the other tests never build.
  set_tests_properties(Layering.${name} PROPERTIES RESOURCE_LOCK skin_build_tree TIMEOUT 300)
  if(expect STREQUAL "refused")
    string(REPLACE "." "\\." header_regex "${header}")
    set_tests_properties(Layering.${name} PROPERTIES
                         PASS_REGULAR_EXPRESSION "${header_regex}: No such file or directory")
  endif()
endfunction()

# The wrong-way includes the layering exists to stop.
skin_layering_case(GlIncludesRender skin_gl render/renderer.hpp refused)
skin_layering_case(GlIncludesPlatform skin_gl platform/gl_context.hpp refused)
skin_layering_case(GlIncludesScene skin_gl scene/scene.hpp refused)
skin_layering_case(SceneIncludesConfig skin_scene config/board_config.hpp refused)
skin_layering_case(ConfigIncludesRender skin_config render/frame_plan.hpp refused)
skin_layering_case(ConfigIncludesPlatform skin_config platform/gl_context.hpp refused)
skin_layering_case(PlatformIncludesConfig skin_kms config/board_config.hpp refused)
skin_layering_case(PlatformIncludesControl skin_kms control/quality_switch.hpp refused)
skin_layering_case(PassesIncludesRender skin_passes render/renderer.hpp refused)
skin_layering_case(PassesIncludesPlatform skin_passes platform/gl_context.hpp refused)
skin_layering_case(RenderIncludesPlatform skin_render platform/gl_context.hpp refused)
skin_layering_case(RenderIncludesKiosk skin_render kiosk/kiosk_loop.hpp refused)
skin_layering_case(ReferenceIncludesPasses skin_reference passes/blur_kernel.hpp refused)
skin_layering_case(ControlIncludesRender skin_control render/renderer.hpp refused)
skin_layering_case(SetupIncludesRender skin_setup render/renderer.hpp refused)
skin_layering_case(KioskIncludesApp skin_kiosk app/cli_common.hpp refused)
skin_layering_case(BenchIncludesKiosk skin_bench kiosk/kiosk_loop.hpp refused)

# Controls: the same mechanism lets every allowed direction through.
skin_layering_case(RenderIncludesPasses skin_render passes/final_pass.hpp compiles)
skin_layering_case(PassesIncludesConfig skin_passes config/render_settings.hpp compiles)
skin_layering_case(ControlIncludesPlatformGpio skin_control platform/gpio/line_source.hpp compiles)
skin_layering_case(KioskIncludesSetup skin_kiosk setup/settings_resolver.hpp compiles)

# Quoted includes are looked up beside the including file first, which the include roots cannot
# stop: cmake/check_includes.py refuses bare and relative includes. It runs on the tree, and on
# a fixture tree with one bare and one relative include, which it must report.
add_test(NAME Layering.IncludesAreWrittenFromTheLayerRoot
         COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/cmake/check_includes.py ${CMAKE_SOURCE_DIR})
set(fixture ${CMAKE_CURRENT_BINARY_DIR}/layering/bad_tree)
file(CONFIGURE OUTPUT ${fixture}/src/gl/texture.hpp CONTENT "#pragma once\n")
file(CONFIGURE OUTPUT ${fixture}/src/gl/program.cpp
     CONTENT "#include \"texture.hpp\"\n#include \"../render/renderer.hpp\"\n")
add_test(NAME Layering.CheckIncludesReportsBareAndRelativeIncludes
         COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/cmake/check_includes.py ${fixture})
set_tests_properties(Layering.CheckIncludesReportsBareAndRelativeIncludes PROPERTIES
  PASS_REGULAR_EXPRESSION "program.cpp:1: #include \"texture.hpp\" is not written from a layer root\nsrc/gl/program.cpp:2: #include \"../render/renderer.hpp\" is not written from a layer root\ncheck_includes: 2 include")
