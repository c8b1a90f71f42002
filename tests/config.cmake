# src/config: board files, quality presets and their fit to a GPU's limits. CPU only.
skin_add_test(test_board_config SOURCES test_board_config.cpp LIBS skin_config)
