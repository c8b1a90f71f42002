# GPIO line reading. skin_gpio_lines is the interface every source implements (plus the clocks,
# errno names and the backends' shared messages), with no libgpiod. The libgpiod calls are all in
# gpiod_v1_backend.cpp (1.6) or gpiod_v2_backend.cpp (2.x), one of them built as an object
# library so skin_gpio_system links it with the real libgpiod and the tests with a fake
# (tests/config.cmake, tests/gpiod_v2.cmake).
add_library(skin_gpio_lines STATIC line_source.cpp gpiod_messages.cpp)
skin_layer_root(skin_gpio_lines platform)
target_compile_options(skin_gpio_lines PRIVATE ${SKIN_WARNINGS})

# The API of the libgpiod found (the top CMakeLists.txt honours SKIN_GPIOD_API when it looks).
set(gpiod_api 0)
if(GPIOD_FOUND)
  string(REGEX MATCH "^[0-9]+" gpiod_major "${GPIOD_VERSION}")
  if(gpiod_major STREQUAL "1" OR gpiod_major STREQUAL "2")
    set(gpiod_api ${gpiod_major})
  endif()
endif()

if(gpiod_api GREATER 0)
  message(STATUS "skin-es: libgpiod ${GPIOD_VERSION} found: building the GPIO quality switch "
                 "on the libgpiod ${gpiod_api}.x API (SKIN_GPIOD_API=${SKIN_GPIOD_API})")
  set(backend skin_gpiod_v${gpiod_api})
  add_library(${backend} OBJECT gpiod_v${gpiod_api}_backend.cpp)
  target_include_directories(${backend} SYSTEM PRIVATE ${GPIOD_INCLUDE_DIRS})
  target_link_libraries(${backend} PUBLIC skin_gpio_lines)
  target_compile_options(${backend} PRIVATE ${SKIN_WARNINGS})
  add_library(skin_gpio_system STATIC system_line_source.cpp $<TARGET_OBJECTS:${backend}>)
  target_link_libraries(skin_gpio_system PUBLIC skin_gpio_lines PkgConfig::GPIOD)
  target_compile_definitions(skin_gpio_system PUBLIC SKIN_HAVE_GPIOD=1
                                                     SKIN_GPIOD_API=${gpiod_api})
else()
  if(GPIOD_FOUND)
    message(STATUS "skin-es: libgpiod ${GPIOD_VERSION} is neither 1.x nor 2.x: the quality "
                   "switch reports it was built without")
  else()
    message(STATUS "skin-es: libgpiod not found: the quality switch reports it was built without")
  endif()
  add_library(skin_gpio_system STATIC no_gpiod_backend.cpp)
  target_link_libraries(skin_gpio_system PUBLIC skin_gpio_lines)
  target_compile_definitions(skin_gpio_system PUBLIC SKIN_GPIOD_API=0)
endif()
target_compile_options(skin_gpio_system PRIVATE ${SKIN_WARNINGS})
