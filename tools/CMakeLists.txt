configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)

# Image and file output (OpenImageIO, unless QTRACE_IMAGE_IO is OFF), shared by the CLI and the tests.
add_library(qtrace_io STATIC image_io.cpp image_io.hpp output_file.cpp output_file.hpp heatmap.cpp heatmap.hpp)
target_include_directories(qtrace_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qtrace_io PRIVATE qtrace_warnings)
if(QTRACE_IMAGE_IO)
  target_link_libraries(qtrace_io PUBLIC PkgConfig::OIIO)
  target_compile_definitions(qtrace_io PRIVATE QTRACE_IMAGE_IO=1)
else()
  target_compile_definitions(qtrace_io PRIVATE QTRACE_IMAGE_IO=0)
endif()
add_library(qtrace::io ALIAS qtrace_io)

add_executable(qtrace
  main.cpp commands.hpp cli_common.cpp cli_common.hpp interrupt.cpp interrupt.hpp
  cmd_devices.cpp cmd_smoke.cpp cmd_render.cpp cmd_emit_glsl.cpp cmd_view.cpp cmd_bench.cpp cmd_field.cpp
  progress.cpp progress.hpp)
target_include_directories(qtrace PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(qtrace PRIVATE qtrace::render qtrace::io nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt qtrace_warnings)
target_precompile_headers(qtrace PRIVATE <vulkan/vulkan_raii.hpp>)
# bench --report runs tools/plot-report.py: from the source tree of this build, else the installed copy.
include(GNUInstallDirs)
target_compile_definitions(qtrace PRIVATE QTRACE_SOURCE_TOOLS="${CMAKE_CURRENT_SOURCE_DIR}"
                                          QTRACE_INSTALL_SHARE="${CMAKE_INSTALL_FULL_DATADIR}/qtrace")
install(TARGETS qtrace RUNTIME DESTINATION bin)
install(PROGRAMS plot-report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/qtrace)
