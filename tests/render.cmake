# src/render: the frame plan and the view culling (CPU), then whole frames on a real headless
# context (GL): culling and LOD, loaded glTF scenes, numerical extremes at the edges of every
# input, and every shipped board and preset through the setup resolver.
skin_add_test(test_frame_plan SOURCES test_frame_plan.cpp LIBS skin_render)
skin_add_test(test_view_culling SOURCES test_view_culling.cpp LIBS skin_render)
skin_add_test(test_whole_frame GL SOURCES test_whole_frame.cpp LIBS skin_render)
skin_add_test(test_culling_lod GL SOURCES test_culling_lod.cpp LIBS skin_render)
skin_add_test(test_gltf_render GL SOURCES test_gltf_render.cpp LIBS skin_render)
skin_add_test(test_extremes GL SOURCES test_extremes.cpp LIBS skin_render)
skin_add_test(test_board_render GL SOURCES test_board_render.cpp LIBS skin_render skin_setup)
add_dependencies(test_board_render skinrender)
skin_add_test(test_msaa GL SOURCES test_msaa.cpp LIBS skin_render skin_setup)
skin_add_test(test_measurement_readback GL SOURCES test_measurement_readback.cpp LIBS skin_render)
# Skin without UVs: pre-integrated beside texture-space skin, and the CLI on the Khronos samples.
skin_add_test(test_no_uv_objects GL SOURCES test_no_uv_objects.cpp LIBS skin_render)
add_dependencies(test_no_uv_objects skinrender)
# Temporal stability (issue 16): a slow orbit and a slow key-light turn against the same motion
# with 4x finer maps, and the same pose twice giving the same frame.
skin_add_test(test_temporal_stability GL SOURCES test_temporal_stability.cpp LIBS skin_bench)
