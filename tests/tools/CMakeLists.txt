qtrace_add_test(test_cli cli_test.cpp view_test.cpp)
add_dependencies(test_cli qtrace)
