# The limits C++ and GLSL share reach the shaders only as defines (kMaxLights, kMaxTaps).
skin_add_test(test_shader_limits GL SOURCES test_shader_limits.cpp LIBS skin_passes)
