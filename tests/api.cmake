# include/skin + src/api: the library as a host links it (skin-es::skin, the built archive or
# .so), its GL state contract, and its symbols.
skin_add_test(test_api GL SOURCES test_api.cpp test_api_gl_state.cpp ${GLAD_DIR}/src/gles2.c
              LIBS skin-es::skin)
# The host's own glad (gles2.c above, an object of the executable, so always linked): were the
# library's loader global, the link would fail with "multiple definition of glad_gl...".
set_source_files_properties(${GLAD_DIR}/src/gles2.c PROPERTIES COMPILE_OPTIONS -fvisibility=default)

# nm over the library: only skin::api is exported; no glad_*/gl*/egl* definitions; no internal
# symbol left undefined (a layer missing from the relocatable link). The shipped library's
# symbols: not in sanitizer trees, whose instrumentation adds its own.
if(NOT SKIN_SANITIZE)
  add_test(NAME ApiSymbols.OnlyTheApiIsExported
           COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/tests/check_library_symbols.py
                   --nm ${CMAKE_NM}
                   $<IF:$<BOOL:${SKIN_SHARED_LIBRARY}>,$<TARGET_FILE:skin_es>,${SKIN_LIBRARY_FILE}>)
endif()

# The installed package as an integrator uses it (scripts/test_install.sh): not in sanitizer
# trees, whose instrumented library a plain example build cannot link.
if(NOT SKIN_SANITIZE)
  add_test(NAME Install.ExampleBuildsAndRunsAgainstTheInstalledPackage
           COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/test_install.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(Install.ExampleBuildsAndRunsAgainstTheInstalledPackage PROPERTIES
                       TIMEOUT 300)
endif()
