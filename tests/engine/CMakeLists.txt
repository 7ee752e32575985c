qtrace_add_test(test_engine engine_test.cpp shader_compiler_test.cpp)
target_precompile_headers(test_engine PRIVATE <vulkan/vulkan_raii.hpp>)
