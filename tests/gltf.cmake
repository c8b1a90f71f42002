# glTF loading, writing and the mesh tools: CPU only, no GL context.
skin_add_test(test_gltf_loader SOURCES test_gltf_loader.cpp LIBS skin_scene)
skin_add_test(test_mesh_tools SOURCES test_mesh_tools.cpp LIBS skin_scene)
# Loaded scenes through the renderer, on a headless context.
skin_add_test(test_gltf_render GL SOURCES test_gltf_render.cpp LIBS skin_render)
