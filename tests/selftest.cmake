# src/selftest and `skinrender selftest`: the smoke test run as a child process on each platform
# (exit codes, its lines, the JUnit file), and each check shown to fail when handed a wrong
# expectation.
skin_add_test(test_selftest GL SOURCES test_selftest.cpp LIBS skin_selftest)
add_dependencies(test_selftest skinrender)
# The layer sees setup, render and reference, and nothing beside it (bench, kiosk) or above.
skin_layering_case(SelftestIncludesBench skin_selftest bench/bench_scatter.hpp refused)
skin_layering_case(SelftestIncludesKiosk skin_selftest kiosk/kiosk_loop.hpp refused)
skin_layering_case(SelftestIncludesApp skin_selftest app/cli_common.hpp refused)
skin_layering_case(SelftestIncludesReference skin_selftest reference/edge_response.hpp compiles)
