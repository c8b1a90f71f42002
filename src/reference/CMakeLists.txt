# The CPU ground-truth renderer (issue 6): double-precision ray casting, surface diffusion with
# the six-Gaussian skin profile, and the image metrics that compare the GPU image against it.
# No GL: it links only the scene types.
add_library(skin_reference STATIC
  bvh.cpp
  image_metrics.cpp
  reference_cache.cpp
  reference_renderer.cpp
  reference_scene.cpp
  surface_diffusion.cpp)
target_link_libraries(skin_reference PUBLIC skin_scene glm::glm Threads::Threads)
target_compile_options(skin_reference PRIVATE ${SKIN_WARNINGS})
