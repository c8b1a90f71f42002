# The speed/accuracy bench (issue 6): the pre-integrated LUT (CPU), the 1-tap copy pass that
# is the fetch-rate yardstick (GL), the sweep itself called as a library (GL), and the
# `reference` command.
skin_add_test(test_preintegrated_lut SOURCES test_preintegrated_lut.cpp LIBS skin_render)
skin_add_test(test_copy_pass GL SOURCES test_copy_pass.cpp LIBS skin_render)
skin_add_test(test_bench GL SOURCES test_bench.cpp LIBS skin_bench)
skin_add_test(test_reference_command SOURCES test_reference_command.cpp LIBS skin_render)
add_dependencies(test_reference_command skinrender)
