# The libgpiod 2.x backend (issue 16), only in a tree configured against libgpiod 2 (Debian 13, or
# scripts/test_gpiod2.sh's build of ../shared/vendor/libgpiod-2.2.4).
if(TARGET skin_gpiod_v2)
  # A fake of the 2.x calls gpiod_v2_backend.cpp makes, linked only into this test: the backend's
  # line settings, requests, chip and line lookups and edge-event reads run without GPIO hardware.
  add_library(skin_fake_gpiod_v2 STATIC fakes/fake_gpiod_v2.cpp)
  target_include_directories(skin_fake_gpiod_v2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fakes)
  target_include_directories(skin_fake_gpiod_v2 SYSTEM PUBLIC ${GPIOD_INCLUDE_DIRS})
  target_compile_options(skin_fake_gpiod_v2 PRIVATE ${SKIN_WARNINGS})
  skin_add_test(test_gpiod_v2_backend
                SOURCES test_gpiod_v2_backend.cpp $<TARGET_OBJECTS:skin_gpiod_v2>
                LIBS skin_control skin_fake_gpiod_v2)
endif()
