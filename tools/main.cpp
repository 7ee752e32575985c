// qtrace: render SDF CSG scenes with sphere, relaxed, enhanced and quadric tracing on Vulkan compute.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "engine/error.hpp"
#include "interrupt.hpp"
#include "version.hpp"

int main(int argc, char** argv) {
  using namespace qtrace;
  cli::install_interrupt_handler();
  CLI::App app("qtrace " QTRACE_VERSION " - Vulkan compute renderer for SDF CSG scenes, reference implementation of quadric tracing");
  app.set_version_flag("--version", "qtrace " QTRACE_VERSION);
  app.require_subcommand(1);
  cli::Run run;
  cli::add_devices_command(app, run);
  cli::add_render_command(app, run);
  cli::add_emit_glsl_command(app, run);
  cli::add_bench_command(app, run);
  cli::add_field_command(app, run);
  cli::add_view_command(app, run);
  cli::add_smoke_command(app, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "qtrace: %s (see qtrace --help)\n", e.what());
    return cli::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qtrace: %s\n", e.what());
    return cli::kExitUsage;
  }

  try {
    return run ? run() : cli::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qtrace: %s\n", engine::describe_failure(e).c_str());
    return cli::exit_code_for(e);
  }
}
