# qtrace_render: the application layer between scenes and Vulkan: the tracing methods (one table,
# methods.def), cameras, the scene -> shader glue, the quadric field, the render pass, settings
# validation and statistics. The command line and the tests call this layer; only engine/ calls
# Vulkan, except where this layer records its passes into engine command buffers.
add_library(qtrace_render STATIC
  methods.def method.cpp method.hpp
  camera.cpp camera.hpp
  settings.cpp settings.hpp
  scene_shader.cpp scene_shader.hpp
  scene_buffers.cpp scene_buffers.hpp
  images.hpp
  gpu_interface.hpp
  quadric_field.cpp quadric_field.hpp
  field_inspect.cpp field_inspect.hpp
  renderer.cpp renderer.hpp
  stats.cpp stats.hpp
  smoke.cpp smoke.hpp)
target_link_libraries(qtrace_render
  PUBLIC qtrace::engine qtrace::scenegen glm::glm nlohmann_json::nlohmann_json
  PRIVATE qtrace_warnings)
target_precompile_headers(qtrace_render PRIVATE <vulkan/vulkan_raii.hpp>)
add_library(qtrace::render ALIAS qtrace_render)
