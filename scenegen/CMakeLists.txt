# qtrace_scenegen: scene files (JSON, OpenSCAD .csg/.scad) -> scene tree -> generated GLSL and the
# CPU reference SDF. No Vulkan: tools and tests that only read scenes link this alone.
add_library(qtrace_scenegen STATIC
  node_kinds.def
  scene.cpp scene.hpp
  scene_build.cpp scene_build.hpp
  json_reader.cpp json_reader.hpp
  scene_json.cpp
  scene_csg.cpp
  precision.cpp
  number_format.cpp number_format.hpp
  glsl_emitter.cpp glsl_emitter.hpp
  cpu_reference.cpp cpu_reference.hpp
  expression.cpp expression.hpp
  prune.cpp prune.hpp
  tape.cpp tape.hpp)
# Consumers include "scenegen/scene.hpp" (path-prefixed, from the project root).
target_include_directories(qtrace_scenegen PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qtrace_scenegen PUBLIC glm::glm fmt::fmt PRIVATE qtrace_warnings)
add_library(qtrace::scenegen ALIAS qtrace_scenegen)
