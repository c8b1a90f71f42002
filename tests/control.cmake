# src/control: the quality switch (debounce, preset selection, faults) on scripted lines. CPU only.
skin_add_test(test_quality_switch SOURCES test_quality_switch.cpp LIBS skin_control)
