# platform/kms_*: the kiosk's KMS output through the DrmApi seam against a scripted fake
# (tests/fakes/fake_drm.*): card selection on recorded board layouts, waiting for a display,
# DRM master, modifier-aware framebuffers, flips paced on a fake vblank clock, unplug and replug.
# No GL, no /dev/dri. test_kms_unit checks the systemd unit this tree installs (configured by
# cmake/packaging.cmake, which gives the test its path) and the sd_notify protocol.
add_library(skin_fake_drm STATIC fakes/fake_drm.cpp)
target_include_directories(skin_fake_drm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fakes)
target_link_libraries(skin_fake_drm PUBLIC skin_kms)
target_compile_options(skin_fake_drm PRIVATE ${SKIN_WARNINGS})

skin_add_test(test_kms_card SOURCES test_kms_card.cpp LIBS skin_fake_drm)
skin_add_test(test_kms_scanout SOURCES test_kms_scanout.cpp LIBS skin_fake_drm)
# The letterbox (no GL) and `skinrender kiosk --output kms` on a machine without a display.
skin_add_test(test_kms_display SOURCES test_kms_display.cpp LIBS skin_kiosk)
add_dependencies(test_kms_display skinrender)

# systemd-analyze verify on the unit (scripts/install_deps.sh installs systemd for it).
find_program(SYSTEMD_ANALYZE_EXECUTABLE systemd-analyze)
skin_add_test(test_kms_unit SOURCES test_kms_unit.cpp LIBS skin_kms)
add_dependencies(test_kms_unit skinrender)
target_compile_definitions(test_kms_unit PRIVATE
  SYSTEMD_ANALYZE="${SYSTEMD_ANALYZE_EXECUTABLE}")
