# src/reference: the CPU reference renderer and the image metrics. CPU only, no GL context.
skin_add_test(test_bvh SOURCES test_bvh.cpp LIBS skin_reference)
skin_add_test(test_surface_diffusion SOURCES test_surface_diffusion.cpp LIBS skin_reference)
skin_add_test(test_reference SOURCES test_reference.cpp LIBS skin_reference)
skin_add_test(test_image_metrics SOURCES test_image_metrics.cpp LIBS skin_reference)
skin_add_test(test_texture_space_profile SOURCES test_texture_space_profile.cpp LIBS skin_reference)
skin_add_test(test_reference_visibility SOURCES test_reference_visibility.cpp LIBS skin_reference)
skin_add_test(test_reference_convergence SOURCES test_reference_convergence.cpp LIBS skin_reference)
