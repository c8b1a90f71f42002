# src/gl: the program-binary cache (GL, both platforms: a round trip, damaged and foreign
# entries, an unwritable folder), framebuffer invalidation (GL), and the command-line option
# that configures the cache (no GL; its source is compiled in, as skinrender's own sources are
# not a library).
skin_add_test(test_program_binary_cache GL SOURCES test_program_binary_cache.cpp LIBS skin_gl)
skin_add_test(test_framebuffer_invalidation GL SOURCES test_framebuffer_invalidation.cpp
              LIBS skin_gl)
skin_add_test(test_program_cache_option
              SOURCES test_program_cache_option.cpp ${CMAKE_SOURCE_DIR}/src/app/program_cache_option.cpp
              LIBS skin_gl CLI11::CLI11)
target_include_directories(test_program_cache_option PRIVATE ${SKIN_INCLUDE_ROOTS}/app)
skin_add_test(test_program_cache_startup GL SOURCES test_program_cache_startup.cpp
              LIBS skin_render)

# Not a test: one start-up per process for scripts/measure_startup.sh.
add_executable(startup_probe startup_probe.cpp)
target_link_libraries(startup_probe PRIVATE skin_render skin_platform)
target_compile_options(startup_probe PRIVATE ${SKIN_WARNINGS})
