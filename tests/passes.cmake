# src/passes: the numbers behind the passes (CPU: the blur fit, a CPU model of the blur shader's
# fp16 arithmetic, the pre-integrated LUT), then each pass on a real headless context (GL),
# including the 1-tap copy pass that is the bench's fetch-rate yardstick and the C++ limits the
# shaders get as defines.
skin_add_test(test_blur_kernel SOURCES test_blur_kernel.cpp LIBS skin_render)
skin_add_test(test_fp16_model SOURCES test_fp16_model.cpp LIBS skin_render)
skin_add_test(test_preintegrated_lut SOURCES test_preintegrated_lut.cpp LIBS skin_render)
# The pre-integrated LUT on a sphere against the CPU reference's scattering (GL).
skin_add_test(test_preintegrated_sphere GL SOURCES test_preintegrated_sphere.cpp
              LIBS skin_render skin_reference)
skin_add_test(test_shader_log SOURCES test_shader_log.cpp LIBS skin_render)
skin_add_test(test_shader_limits GL SOURCES test_shader_limits.cpp LIBS skin_passes)
skin_add_test(test_irradiance_pass GL SOURCES test_irradiance_pass.cpp LIBS skin_render)
skin_add_test(test_shadow_pass GL SOURCES test_shadow_pass.cpp LIBS skin_render)
skin_add_test(test_hair_shadow_pass GL SOURCES test_hair_shadow_pass.cpp LIBS skin_render)
skin_add_test(test_poisson_blur_pass GL SOURCES test_poisson_blur_pass.cpp LIBS skin_render)
skin_add_test(test_final_pass GL SOURCES test_final_pass.cpp LIBS skin_render)
skin_add_test(test_copy_pass GL SOURCES test_copy_pass.cpp LIBS skin_render)
# The sky/ground ambient through the irradiance and final passes and the renderer (GL).
skin_add_test(test_ambient_light GL SOURCES test_ambient_light.cpp LIBS skin_render)
# Issue 14: stage 0 (and the folded stages) per pixel, the blurred stages from their levels, and
# the shadow caster's specular shadowed per pixel or by the diffuse's luminance (GL).
skin_add_test(test_final_per_pixel GL SOURCES test_final_per_pixel.cpp LIBS skin_render)
