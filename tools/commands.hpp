#pragma once
// Each qtrace subcommand registers itself on the CLI11 app and sets `run` to its body,
// which returns the process exit code.
#include <functional>

#include <CLI/CLI.hpp>

namespace qtrace::cli {

using Run = std::function<int()>;

void add_devices_command(CLI::App& app, Run& run);
void add_smoke_command(CLI::App& app, Run& run);
void add_render_command(CLI::App& app, Run& run);
void add_emit_glsl_command(CLI::App& app, Run& run);
void add_view_command(CLI::App& app, Run& run);
void add_bench_command(CLI::App& app, Run& run);
void add_field_command(CLI::App& app, Run& run);

}  // namespace qtrace::cli
