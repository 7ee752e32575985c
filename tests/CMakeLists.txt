# One test executable per area, registered with CTest through gtest_discover_tests.
# Every test runs on lavapipe with the Khronos validation layer on (QTRACE_VALIDATION=1); a
# validation message fails the test (tests/support/gpu_fixture.hpp).
find_package(GTest REQUIRED)
include(GoogleTest)

# Paths reach the tests as compile definitions (tests/support); the environment carries only the
# validation switch, which also reaches the qtrace processes the CLI tests start.
set(QTRACE_TEST_ENV "QTRACE_VALIDATION=1")

# qtrace_add_test(NAME src...) : a GoogleTest executable linked with the test support library.
function(qtrace_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE qtrace_test_support GTest::gtest_main qtrace_warnings)
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES ENVIRONMENT "${QTRACE_TEST_ENV}" TIMEOUT 300)
endfunction()

add_subdirectory(support)
add_subdirectory(engine)     # Vulkan objects, glslang, timestamps, device selection, validation
add_subdirectory(scenegen)   # scene files, generated GLSL (golden), CPU reference (no GPU)
add_subdirectory(tracers)    # the closed-form intersector the render tests compare against
add_subdirectory(quadric)    # quadric math (glsl/quadric/quadric.glsl) vs a double-precision oracle
add_subdirectory(render)     # GPU: generated SDF vs CPU, tracers vs closed form and ground truth, `qtrace render`
add_subdirectory(tools)      # the command line: help, smoke render, bad input, outputs
add_subdirectory(fuzz)       # the scene readers under seeded mutations (libFuzzer targets: QTRACE_FUZZ)
if(QTRACE_SANITIZE)
  add_subdirectory(sanitizer)  # keeps the Vulkan driver and layer mapped for LeakSanitizer
endif()
