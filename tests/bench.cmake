# src/bench: the speed/accuracy sweep called as a library on a live context, and its reports.
skin_add_test(test_bench GL SOURCES test_bench.cpp LIBS skin_bench)
