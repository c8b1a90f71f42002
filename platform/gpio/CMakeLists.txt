# GPIO line reading. skin_gpio_lines is the interface every source implements (plus the clocks
# and errno names), with no libgpiod; the libgpiod 1.6 calls are all in gpiod_v1_backend.cpp,
# built once as an object library so skin_gpio_system links it with the real libgpiod and the
# tests with a fake (tests/control.cmake).
add_library(skin_gpio_lines STATIC line_source.cpp)
skin_layer_root(skin_gpio_lines platform)
target_compile_options(skin_gpio_lines PRIVATE ${SKIN_WARNINGS})

if(GPIOD_FOUND)
  message(STATUS "skin-es: libgpiod ${GPIOD_VERSION} found: building the GPIO quality switch")
  add_library(skin_gpiod_v1 OBJECT gpiod_v1_backend.cpp)
  target_include_directories(skin_gpiod_v1 SYSTEM PRIVATE ${GPIOD_INCLUDE_DIRS})
  target_link_libraries(skin_gpiod_v1 PUBLIC skin_gpio_lines)
  target_compile_options(skin_gpiod_v1 PRIVATE ${SKIN_WARNINGS})
  add_library(skin_gpio_system STATIC system_line_source.cpp $<TARGET_OBJECTS:skin_gpiod_v1>)
  target_link_libraries(skin_gpio_system PUBLIC skin_gpio_lines PkgConfig::GPIOD)
  target_compile_definitions(skin_gpio_system PUBLIC SKIN_HAVE_GPIOD=1)
else()
  message(STATUS "skin-es: libgpiod 1.x not found: the quality switch reports it was built without")
  add_library(skin_gpio_system STATIC no_gpiod_backend.cpp)
  target_link_libraries(skin_gpio_system PUBLIC skin_gpio_lines)
endif()
target_compile_options(skin_gpio_system PRIVATE ${SKIN_WARNINGS})
