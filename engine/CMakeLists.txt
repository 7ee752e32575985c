# qtrace_engine: the generic Vulkan layer. Instance, device selection and submission (context),
# memory (buffer, image), compute pipelines, timestamps, run-time GLSL (shader_compiler) and a
# window that presents images (window, presenter). Nothing here knows about scenes or tracers.
add_library(qtrace_engine STATIC
  context.cpp context.hpp
  buffer.cpp buffer.hpp
  image.cpp image.hpp
  pipeline.cpp pipeline.hpp
  timestamps.cpp timestamps.hpp
  presenter.cpp presenter.hpp
  window.cpp window.hpp
  shader_compiler.cpp shader_compiler.hpp
  bytes.hpp error.hpp)
target_include_directories(qtrace_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qtrace_engine
  PUBLIC Vulkan::Vulkan qtrace::shaders
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits glfw qtrace_warnings)
# vulkan_raii.hpp is expensive to parse: precompile it once for the engine's sources.
target_precompile_headers(qtrace_engine PRIVATE <vulkan/vulkan_raii.hpp>)
add_library(qtrace::engine ALIAS qtrace_engine)
