# Renderer tests: the numbers behind the passes (CPU), then each pass and whole frames on a
# real headless context (GL), then the command-line tool.
skin_add_test(test_blur_kernel SOURCES test_blur_kernel.cpp LIBS skin_render)
skin_add_test(test_frame_plan SOURCES test_frame_plan.cpp LIBS skin_render)
skin_add_test(test_shader_log SOURCES test_shader_log.cpp LIBS skin_render)
skin_add_test(test_platform GL SOURCES test_platform.cpp LIBS skin_render)
skin_add_test(test_irradiance_pass GL SOURCES test_irradiance_pass.cpp LIBS skin_render)
skin_add_test(test_shadow_pass GL SOURCES test_shadow_pass.cpp LIBS skin_render)
skin_add_test(test_poisson_blur_pass GL SOURCES test_poisson_blur_pass.cpp LIBS skin_render)
skin_add_test(test_final_pass GL SOURCES test_final_pass.cpp LIBS skin_render)
skin_add_test(test_whole_frame GL SOURCES test_whole_frame.cpp LIBS skin_render)
skin_add_test(test_cli SOURCES test_cli.cpp LIBS skin_render)
add_dependencies(test_cli skinrender)
