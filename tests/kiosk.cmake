# src/kiosk: pose-script interpolation (no GL), and the headless loop itself: a soak
# with preset switching and LOD crossings, dump faults, recovery, SIGTERM and SIGHUP (GL).
skin_add_test(test_kiosk GL SOURCES test_kiosk.cpp LIBS skin_kiosk)

# The LeakSanitizer step's canary (scripts/test.sh --lsan-soak), in sanitizer builds only. It
# runs KioskTest.DISABLED_LsanCanary..., which leaks from our code inside the loop, under the
# step's ASAN_OPTIONS and LSAN_OPTIONS. It passes only when LeakSanitizer reports that leak with
# our function as the allocating frame, and on OSMesa, where Mesa's own leaks are, only when
# tests/lsan_mesa.supp was also in effect. A step with leak detection off, or with
# suppressions that hide our code, therefore fails. `test.sh --sanitize` turns leaks off and
# leaves the canary out.
if(SKIN_SANITIZE)
  set(canary_platforms egl)
  if(OSMESA_FOUND)
    list(APPEND canary_platforms osmesa)
  endif()
  set(canary_report
      "Direct leak of [0-9]+ byte\\(s\\) in [0-9]+ object\\(s\\) allocated from:\n[^\n]* in operator new[^\n]*\n[^\n]* in lsanCanaryLeak ")
  foreach(p ${canary_platforms})
    set(expected "${canary_report}")
    if(p STREQUAL "osmesa")
      string(APPEND expected ".*Suppressions used:.* libOSMesa\\.so")
    endif()
    add_test(NAME ${p}.LsanCanary.LeakFromOurCodeIsReported
             COMMAND test_kiosk --gtest_also_run_disabled_tests
                     --gtest_filter=KioskTest.DISABLED_LsanCanary*)
    set_tests_properties(${p}.LsanCanary.LeakFromOurCodeIsReported PROPERTIES
                         ENVIRONMENT "SKIN_TEST_PLATFORM=${p}"
                         PASS_REGULAR_EXPRESSION "${expected}")
  endforeach()
endif()

# The kiosk shows the user's glTF head: scene, sidecar and asset_roots from a board file
# (relative to it), --scene/--sidecar winning over them, --size, and SIGHUP reloading a changed
# scene while a broken one leaves the old scene on screen (GL).
skin_add_test(test_kiosk_scene GL SOURCES test_kiosk_scene.cpp LIBS skin_kiosk)
# `skinrender kiosk` as a child process: a bad scene is one line and exit 2 before any context,
# a board file naming a scene from the systemd unit's command line, and issue 16's command on
# the scanned head of ../shared/assets (about 25 s on llvmpipe).
skin_add_test(test_kiosk_cli SOURCES test_kiosk_cli.cpp LIBS skin_scene skin_base)
add_dependencies(test_kiosk_cli skinrender)
