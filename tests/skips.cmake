# tests/check_skips.py, which scripts/test.sh runs on ctest's JUnit file so that with CI=true a skip
# not listed in tests/allowed_skips.txt fails the run: its parser and rules on fixtures shaped as
# Debian 12's ctest 3.25 writes them, and the repo's list itself.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME CheckSkips.SelfTest
           COMMAND ${Python3_EXECUTABLE} -B -m unittest -v test_check_skips
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
