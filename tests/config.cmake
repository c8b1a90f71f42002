# src/config: board files, quality presets and their fit to a GPU's limits. CPU only.
skin_add_test(test_board_config SOURCES test_board_config.cpp LIBS skin_config)
# skinrender render --board on hostile files (200,000 '[', /dev/zero, a FIFO, over the size
# cap), run as a child process: exit 2, one line, peak RSS from wait4().
skin_add_test(test_board_cli SOURCES test_board_cli.cpp LIBS skin_config)
add_dependencies(test_board_cli skinrender)
# The board folders `--board NAME` and `skinrender boards` search before the embedded boards
# (SKIN_BOARD_PATH, shadowing, order, hostile files), in the library and through the program.
skin_add_test(test_board_search SOURCES test_board_search.cpp LIBS skin_config
              nlohmann_json::nlohmann_json)
add_dependencies(test_board_search skinrender)
