# The GPIO quality switch. skin_gpio_logic is the pure part (debounce, preset selection,
# gpio-check text); the libgpiod 1.6 calls are all in gpiod_v1_backend.cpp, built once as an
# object library so skin_gpio links it with the real libgpiod and the tests with a fake
# (tests/config.cmake).
add_library(skin_gpio_logic STATIC selector_debouncer.cpp quality_switch.cpp)
target_include_directories(skin_gpio_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skin_gpio_logic PUBLIC skin_config)
target_compile_options(skin_gpio_logic PRIVATE ${SKIN_WARNINGS})

if(GPIOD_FOUND)
  message(STATUS "skin-es: libgpiod ${GPIOD_VERSION} found: building the GPIO quality switch")
  add_library(skin_gpiod_v1 OBJECT gpiod_v1_backend.cpp)
  target_include_directories(skin_gpiod_v1 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(skin_gpiod_v1 SYSTEM PRIVATE ${GPIOD_INCLUDE_DIRS})
  target_link_libraries(skin_gpiod_v1 PUBLIC skin_gpio_logic)
  target_compile_options(skin_gpiod_v1 PRIVATE ${SKIN_WARNINGS})
  add_library(skin_gpio STATIC gpio_check.cpp system_line_source.cpp $<TARGET_OBJECTS:skin_gpiod_v1>)
  target_link_libraries(skin_gpio PUBLIC skin_gpio_logic PkgConfig::GPIOD)
  target_compile_definitions(skin_gpio PUBLIC SKIN_HAVE_GPIOD=1)
else()
  message(STATUS "skin-es: libgpiod 1.x not found: the quality switch reports it was built without")
  add_library(skin_gpio STATIC gpio_check.cpp no_gpiod_backend.cpp)
  target_link_libraries(skin_gpio PUBLIC skin_gpio_logic)
endif()
target_compile_options(skin_gpio PRIVATE ${SKIN_WARNINGS})
