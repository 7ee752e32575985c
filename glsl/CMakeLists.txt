# Every file under glsl/ is embedded into the binary at build time (glsl/embed.cmake), so that
# qtrace works from the build tree and after installation without looking for files on disk.
file(GLOB_RECURSE QTRACE_GLSL_FILES CONFIGURE_DEPENDS
  RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl ${CMAKE_CURRENT_SOURCE_DIR}/*.comp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(SORT QTRACE_GLSL_FILES)

set(_abs "")
foreach(f IN LISTS QTRACE_GLSL_FILES)
  list(APPEND _abs ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()

set(_out ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${_out}
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR} "-DFILES=${QTRACE_GLSL_FILES}" -DOUT=${_out}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${_abs} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding GLSL sources"
  VERBATIM)

add_library(qtrace_shaders STATIC ${_out} embedded_shaders.hpp)
target_include_directories(qtrace_shaders PUBLIC ${PROJECT_SOURCE_DIR})
add_library(qtrace::shaders ALIAS qtrace_shaders)
