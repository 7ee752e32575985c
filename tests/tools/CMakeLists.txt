qtrace_add_test(test_cli cli_test.cpp view_test.cpp output_crash_test.cpp hostile_scene_cli_test.cpp
  progress_test.cpp plot_report_test.cpp interrupt_test.cpp)
# util: forkpty, for the progress line under a pseudo-terminal.
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json util)
add_dependencies(test_cli qtrace)
# tools/output_file (staged, exclusive, crash-safe outputs) at the library level. CPU only.
qtrace_add_test(test_output output_file_test.cpp)
