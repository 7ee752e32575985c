# scenegen tests: scene formats, bad input, CPU reference, generated GLSL (golden files) and its
# compilation with glslang. None needs a GPU.
# Regenerate the golden files: QTRACE_REGEN_GOLDEN=1 ./scenegen_tests --gtest_filter='scenegenGlsl.Golden*'
qtrace_add_test(scenegen_tests
  test_util.hpp
  json_scene_test.cpp
  csg_scene_test.cpp
  load_scene_test.cpp
  cpu_reference_test.cpp
  glsl_emitter_test.cpp
  glsl_compile_test.cpp
  node_kinds_test.cpp
  prune_test.cpp
  hostile_input_test.cpp
  precision_test.cpp)
target_link_libraries(scenegen_tests PRIVATE qtrace::scenegen)
target_compile_definitions(scenegen_tests PRIVATE QTRACE_SCENEGEN_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
