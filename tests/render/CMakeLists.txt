# GPU integration tests: the generated SDF on the GPU vs the CPU, tracers vs closed-form
# intersections and the ground truth, and the `qtrace render` command line.
qtrace_add_test(test_render sdf_gpu_test.cpp tracer_accuracy_test.cpp paper_scenes_test.cpp render_cli_test.cpp
  quadric_test.cpp extremes_test.cpp render_pass_compile_test.cpp prune_gpu_test.cpp field_cli_test.cpp
  field_inspect_test.cpp determinism_test.cpp box_pixels_test.cpp)
target_link_libraries(test_render PRIVATE nlohmann_json::nlohmann_json)
target_precompile_headers(test_render PRIVATE <vulkan/vulkan_raii.hpp>)
add_dependencies(test_render qtrace)
