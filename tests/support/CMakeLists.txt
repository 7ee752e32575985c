# Shared by every test executable: the validated GPU fixture and the closed-form ray intersector.
add_library(qtrace_test_support STATIC
  gpu_fixture.cpp gpu_fixture.hpp
  run_cli.cpp run_cli.hpp
  analytic.cpp analytic.hpp)
target_include_directories(qtrace_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(qtrace_test_support PUBLIC qtrace::render qtrace::io glm::glm GTest::gtest PRIVATE qtrace_warnings)
target_compile_definitions(qtrace_test_support PUBLIC
  QTRACE_TEST_BINARY="$<TARGET_FILE:qtrace>"
  QTRACE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
