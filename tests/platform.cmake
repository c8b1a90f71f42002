# platform/: the headless contexts (GL), and GPIO line reading. Each libgpiod backend is tested
# against a fake of the calls it makes (linked instead of the library, NUT's way), so its real
# request flags, active-low, bias and event handling run without GPIO hardware; test_gpiod_real
# runs the library this tree was built against on a machine with no GPIO chip.
skin_add_test(test_platform GL SOURCES test_platform.cpp LIBS skin_render)

if(TARGET skin_gpiod_v1)
  add_library(skin_fake_gpiod STATIC fakes/fake_gpiod.cpp)
  target_include_directories(skin_fake_gpiod PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fakes)
  target_include_directories(skin_fake_gpiod SYSTEM PRIVATE ${GPIOD_INCLUDE_DIRS})
  target_compile_options(skin_fake_gpiod PRIVATE ${SKIN_WARNINGS})
  skin_add_test(test_gpiod_backend SOURCES test_gpiod_backend.cpp $<TARGET_OBJECTS:skin_gpiod_v1>
                LIBS skin_control skin_fake_gpiod)
endif()

# Only in a tree configured against libgpiod 2 (scripts/test_gpiod2.sh on Debian 12).
if(TARGET skin_gpiod_v2)
  add_library(skin_fake_gpiod_v2 STATIC fakes/fake_gpiod_v2.cpp)
  target_include_directories(skin_fake_gpiod_v2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fakes)
  target_include_directories(skin_fake_gpiod_v2 SYSTEM PUBLIC ${GPIOD_INCLUDE_DIRS})
  target_compile_options(skin_fake_gpiod_v2 PRIVATE ${SKIN_WARNINGS})
  skin_add_test(test_gpiod_v2_backend
                SOURCES test_gpiod_v2_backend.cpp $<TARGET_OBJECTS:skin_gpiod_v2>
                LIBS skin_control skin_fake_gpiod_v2)
endif()

skin_add_test(test_gpiod_real SOURCES test_gpiod_real.cpp LIBS skin_setup)
