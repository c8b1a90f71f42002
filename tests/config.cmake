# Board configs, quality presets and the GPIO quality switch (issue 5). No GL: none is a GL test.
skin_add_test(test_board_config SOURCES test_board_config.cpp LIBS skin_config)
skin_add_test(test_quality_switch SOURCES test_quality_switch.cpp LIBS skin_control)

if(TARGET skin_gpiod_v1)
  # A fake of the libgpiod 1.6 calls gpiod_v1_backend.cpp makes, linked only into this test: the
  # backend's real request flags, active-low, bias and event handling run without GPIO hardware.
  add_library(skin_fake_gpiod STATIC fakes/fake_gpiod.cpp)
  target_include_directories(skin_fake_gpiod PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fakes)
  target_include_directories(skin_fake_gpiod SYSTEM PRIVATE ${GPIOD_INCLUDE_DIRS})
  target_compile_options(skin_fake_gpiod PRIVATE ${SKIN_WARNINGS})
  skin_add_test(test_gpiod_backend SOURCES test_gpiod_backend.cpp $<TARGET_OBJECTS:skin_gpiod_v1>
                LIBS skin_control skin_fake_gpiod)
endif()

# The real library (or the build without it) on a machine with no GPIO chip.
skin_add_test(test_gpiod_real SOURCES test_gpiod_real.cpp LIBS skin_setup)
