# src/scene: the built-in head, glTF loading and writing, the mesh tools and the skin profile table. CPU only.
skin_add_test(test_gltf_loader SOURCES test_gltf_loader.cpp LIBS skin_scene)
skin_add_test(test_mesh_tools SOURCES test_mesh_tools.cpp LIBS skin_scene)
skin_add_test(test_skin_profile SOURCES test_skin_profile.cpp LIBS skin_scene)
skin_add_test(test_default_head SOURCES test_default_head.cpp LIBS skin_scene)
# Hostile files run through the skinrender binary as a child: exit code, message, peak RSS.
skin_add_test(test_hostile_inputs SOURCES test_hostile_inputs.cpp LIBS skin_scene)
add_dependencies(test_hostile_inputs skinrender)
