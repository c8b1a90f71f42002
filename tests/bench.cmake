# src/bench: the speed/accuracy sweep called as a library on a live context, and its reports.
skin_add_test(test_bench GL SOURCES test_bench.cpp LIBS skin_bench)
# The report's text, CSV and JSON from a hand-made run, and scripts/plot_bench.py on its JSON.
skin_add_test(test_bench_report SOURCES test_bench_report.cpp LIBS skin_bench)
# Guards on the accuracy measures: the generic-mesa presets order by red scattering error on
# the default head, and high's blur and slab edge meet the issue's goals.
skin_add_test(test_bench_accuracy GL SOURCES test_bench_accuracy.cpp LIBS skin_bench)
