# The kiosk (issue 7): pose-script interpolation (no GL), and the headless loop itself: a soak
# with preset switching and LOD crossings, dump faults, recovery and SIGTERM (GL).
set(SKIN_KIOSK_SRC
    ${CMAKE_SOURCE_DIR}/src/app/kiosk_loop.cpp ${CMAKE_SOURCE_DIR}/src/app/kiosk_display.cpp
    ${CMAKE_SOURCE_DIR}/src/app/kiosk_dump.cpp ${CMAKE_SOURCE_DIR}/src/app/kiosk_stats.cpp
    ${CMAKE_SOURCE_DIR}/src/app/kiosk_pose_script.cpp ${CMAKE_SOURCE_DIR}/src/app/kiosk_signals.cpp
    ${CMAKE_SOURCE_DIR}/src/app/scripted_line_source.cpp)
skin_add_test(test_kiosk GL SOURCES test_kiosk.cpp ${SKIN_KIOSK_SRC}
              LIBS skin_render skin_gpio skin_kms)
target_include_directories(test_kiosk PRIVATE ${CMAKE_SOURCE_DIR}/src/app)
