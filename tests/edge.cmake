# The closed-form shadow edge: the built-in slab scene and the edge response's fit. CPU only.
skin_add_test(test_edge_response SOURCES test_edge_response.cpp LIBS skin_reference)
skin_add_test(test_slab_scene SOURCES test_slab_scene.cpp LIBS skin_setup skin_reference)
