# Only in the sanitizer build (QTRACE_SANITIZE=ON, tools/test.sh --sanitize): a small library that
# the test processes preload so that the Vulkan driver and layer stay mapped until LeakSanitizer
# runs (see keep_vulkan_libraries.cpp). It is not instrumented itself: it is also preloaded into
# processes that have no sanitizer runtime.
add_library(qtrace_keep_vulkan_libraries MODULE keep_vulkan_libraries.cpp)
target_compile_options(qtrace_keep_vulkan_libraries PRIVATE -fno-sanitize=all)
target_link_options(qtrace_keep_vulkan_libraries PRIVATE -fno-sanitize=all)
target_link_libraries(qtrace_keep_vulkan_libraries PRIVATE ${CMAKE_DL_LIBS})
