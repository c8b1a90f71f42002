# Board configs through the renderer (issue 5): every shipped board and preset renders on the
# live context, preset switching leaks nothing, and a switch fault still renders. It also runs
# skinrender itself, end to end.
skin_add_test(test_board_render GL SOURCES test_board_render.cpp LIBS skin_render skin_setup)
add_dependencies(test_board_render skinrender)
