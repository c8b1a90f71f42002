# src/base: image files, the atomic write, the CPU tone map and sRGB. CPU only.
skin_add_test(test_image_io SOURCES test_image_io.cpp LIBS skin_base)
skin_add_test(test_atomic_file SOURCES test_atomic_file.cpp LIBS skin_base)
skin_add_test(test_tone_map SOURCES test_tone_map.cpp LIBS skin_base)
skin_add_test(test_checked_arithmetic SOURCES test_checked_arithmetic.cpp LIBS skin_base)
