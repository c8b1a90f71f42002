# src/app: skinrender itself, run as a child process (options, exit codes, outputs).
skin_add_test(test_cli SOURCES test_cli.cpp LIBS skin_render skin_platform skin_gpio_system)
add_dependencies(test_cli skinrender)
skin_add_test(test_reference_command SOURCES test_reference_command.cpp LIBS skin_render)
add_dependencies(test_reference_command skinrender)
