# The closed-form shadow edge: the built-in slab scene and the edge response's fit. CPU only.
skin_add_test(test_edge_response SOURCES test_edge_response.cpp LIBS skin_reference)
skin_add_test(test_slab_scene SOURCES test_slab_scene.cpp LIBS skin_setup skin_reference)
# Issue 14: the light map's coarser levels, and blur stages run at them (GL; the fit and the
# row model's checks run on the CPU in the same binaries).
skin_add_test(test_downsample_pass GL SOURCES test_downsample_pass.cpp LIBS skin_render)
skin_add_test(test_blur_levels GL SOURCES test_blur_levels.cpp LIBS skin_render)
