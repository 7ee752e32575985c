cmake_minimum_required(VERSION 3.25)
project(qtrace VERSION 0.1.0 DESCRIPTION "Vulkan compute renderer for SDF CSG scenes; reference implementation of quadric tracing" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(QTRACE_BUILD_TESTS "Build the qtrace test suite" ${PROJECT_IS_TOP_LEVEL})
# A fuzzing build (tools/fuzz.sh): only the scene readers and the libFuzzer targets of tests/fuzz,
# instrumented for coverage, ASan and UBSan. Needs clang (CXX=clang++) in a build folder of its own.
option(QTRACE_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang)" OFF)
# Image files (PNG, EXR) through OpenImageIO. OFF builds a qtrace without it, which refuses image
# outputs but renders, benchmarks and writes its statistics (tools/bundle.sh: a small folder that
# runs on a machine without the build's packages). The tests read images, so they need it ON.
option(QTRACE_IMAGE_IO "Image files (PNG, EXR) through OpenImageIO" ON)
if(NOT QTRACE_IMAGE_IO AND QTRACE_BUILD_TESTS)
  message(FATAL_ERROR "the tests read images: configure -DQTRACE_IMAGE_IO=OFF together with -DQTRACE_BUILD_TESTS=OFF")
endif()
# The sanitizer build (tools/test.sh --sanitize, into build-asan/): everything with ASan and
# UBSan. vptr is off because Debian's glslang is built without RTTI, which UBSan's vptr check needs.
option(QTRACE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(QTRACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Debian 12 packages only (tools/install-deps.sh installs them).
find_package(Threads REQUIRED)          # must precede glslang (KhronosGroup/glslang#3125)
find_package(Vulkan REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(glfw3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
# The OpenImageIO CMake config lists a non-existent opencv4 include folder; use pkg-config instead.
if(QTRACE_IMAGE_IO)
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
endif()

# Warnings for our own targets only.
add_library(qtrace_warnings INTERFACE)
target_compile_options(qtrace_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

if(QTRACE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "QTRACE_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ (tools/fuzz.sh does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(scenegen)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(glsl)       # qtrace_shaders: the GLSL library, embedded into the binary
add_subdirectory(scenegen)   # qtrace_scenegen: scene files -> scene tree -> GLSL + CPU reference
add_subdirectory(engine)     # qtrace_engine: the generic Vulkan layer, glslang, timestamps, window
add_subdirectory(render)     # qtrace_render: methods, cameras, quadric field, render pass, statistics
add_subdirectory(tools)      # qtrace executable: render, bench, view, emit-glsl

if(QTRACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
