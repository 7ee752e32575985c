# The scene readers under hostile input (docs/reliability.md).
#   QTRACE_FUZZ=OFF (the normal build): test_fuzz_replay, a deterministic GoogleTest that replays the
#     shipped scenes and a few thousand seeded mutations.
#   QTRACE_FUZZ=ON (clang only, a build folder of its own: tools/fuzz.sh): the libFuzzer targets
#     fuzz_json_scene and fuzz_csg_scene, with AddressSanitizer and UndefinedBehaviorSanitizer.
if(QTRACE_FUZZ)
  foreach(target json csg)
    add_executable(fuzz_${target}_scene fuzz_${target}_scene.cpp scene_fuzz.cpp scene_fuzz.hpp)
    target_include_directories(fuzz_${target}_scene PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    target_link_libraries(fuzz_${target}_scene PRIVATE qtrace::scenegen qtrace_warnings)
    target_link_options(fuzz_${target}_scene PRIVATE -fsanitize=fuzzer)
  endforeach()
  return()
endif()

qtrace_add_test(test_fuzz_replay mutation_test.cpp scene_fuzz.cpp scene_fuzz.hpp)
target_link_libraries(test_fuzz_replay PRIVATE qtrace::scenegen)
