// qtrace: render SDF CSG scenes with sphere, relaxed, enhanced and quadric tracing on Vulkan compute.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "error.hpp"
#include "output_file.hpp"
#include "scene.hpp"
#include "version.hpp"

int main(int argc, char** argv) {
  using namespace qtrace;
  CLI::App app("qtrace " QTRACE_VERSION " - Vulkan compute renderer for SDF CSG scenes, reference implementation of quadric tracing");
  app.set_version_flag("--version", "qtrace " QTRACE_VERSION);
  app.require_subcommand(1);
  cli::Run run;
  cli::add_devices_command(app, run);
  cli::add_render_command(app, run);
  cli::add_emit_glsl_command(app, run);
  cli::add_smoke_command(app, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "qtrace: %s\n", e.what());
    std::fprintf(stderr, "run 'qtrace --help' for usage\n");
    return cli::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qtrace: %s\n", e.what());
    return cli::kExitUsage;
  }

  try {
    return run ? run() : cli::kExitUsage;
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "qtrace: %s\n", e.what());
    return cli::kExitUsage;
  } catch (const scene::InputError& e) {
    std::fprintf(stderr, "qtrace: %s\n", e.what());
    return cli::kExitUsage;
  } catch (const io::OutputError& e) {
    std::fprintf(stderr, "qtrace: %s\n", e.what());
    return cli::kExitUsage;
  } catch (const engine::NoDeviceError& e) {
    std::fprintf(stderr, "qtrace: %s\n", e.what());
    return cli::kExitUsage;
  } catch (const engine::ShaderCompileError& e) {
    std::fprintf(stderr, "qtrace: %s\n", e.what());
    return cli::kExitUsage;
  } catch (const vk::SystemError& e) {
    std::fprintf(stderr, "qtrace: Vulkan call failed: %s\n", e.what());
    return cli::kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qtrace: %s\n", e.what());
    return cli::kExitFailure;
  }
}
