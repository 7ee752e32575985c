#pragma once
// Helpers shared by the qtrace subcommands: option parsing, engine set-up, exit codes.
#include <glm/glm.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/context.hpp"
#include "render/method.hpp"
#include "render/quadric_field.hpp"
#include "render/scene_shader.hpp"
#include "render/settings.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::cli {

// A bad command line or option value. Exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // an internal or Vulkan failure
constexpr int kExitUsage = 2;    // bad input: options, scene files, outputs, no device, shader errors

struct Size2 { int width = 0, height = 0; };
// "640x480" -> {640, 480}; both in [1, 16384].
Size2 parse_size(const std::string& text, const std::string& option);
// "1,2.5,-3" -> {1, 2.5, -3}; finite numbers only.
glm::dvec3 parse_vec3(const std::string& text, const std::string& option);

// A --method/--methods list (render/method.hpp, parse_method_list); a bad entry is a UsageError
// that names the option. Without the ground truth, the reference is not accepted (bench).
std::vector<render::Method> parse_methods(const std::string& text, const std::string& option, bool ground_truth = true);

// The settings of a render of `scene` at `size`: its camera (or the default one), the iteration limit.
render::RenderSettings scene_settings(const scene::Scene& scene, Size2 size, int iterations);

// --prune, --prune-res and --prune-min (render, bench, view). `modes` is "on" or "off"; with
// `list`, a comma-separated list of them (bench compares both in one run).
struct PruneCli {
  std::string modes = "on";
  std::string resolution = "auto";  // or a number of cells
  int min_primitives = render::PruneOptions{}.min_primitives;
  int field_min_primitives = render::PruneOptions{}.field_min_primitives;
  std::string mode = "tape";
};
void add_prune_options(CLI::App& cmd, PruneCli& prune, bool list = false);
// The modes asked for (true = on), each once; throws UsageError for anything else.
std::vector<bool> parse_prune_modes(const std::string& text, bool list = false);

// --start box|camera (render, view; bench takes a list, e.g. box,camera): where rays start marching.
// Returns the modes asked for (true = camera), each once.
std::vector<bool> parse_start_modes(const std::string& text, bool list = false);
void add_start_option(CLI::App& cmd, std::string& start, bool list = false);
// --prune-mode tape|guards.
render::PruneMode parse_prune_mode(const PruneCli& prune);
// What scene_shader builds for them; throws UsageError for values outside their ranges.
render::PruneOptions prune_options(const PruneCli& prune, bool build);

// Options every GPU subcommand takes.
struct EngineOptions {
  int device = -1;          // --device N; -1 = QTRACE_DEVICE or automatic
  bool validation = false;  // --validation
};
void add_engine_options(CLI::App& cmd, EngineOptions& opts);
std::unique_ptr<engine::Context> make_context(const EngineOptions& opts);

// --quiet (render, bench, field): no progress line on stderr (tools/progress.hpp; it is drawn only
// on a terminal anyway).
void add_quiet_option(CLI::App& cmd, bool& quiet);

// Throws UsageError unless `path` is empty or ends in `ext` (".png", ".exr", ".json"), and for an
// image (".png", ".exr") in a build without image files (require_image_files).
void require_extension(const std::string& path, const char* ext, const char* option);
// Throws UsageError naming `option` in a build without image files (cmake -DQTRACE_IMAGE_IO=OFF).
void require_image_files(const char* option);

class Progress;
// The progress callback of a quadric field build: "PREFIX | quadric field: D/T layers | elapsed" on
// the progress line, and a check for Ctrl-C (tools/interrupt.hpp) after every layer.
render::FieldProgress field_progress(Progress& progress, std::string prefix);

// "llvmpipe (LLVM 15.0.6, 256 bits) / llvmpipe: Mesa 22.3.6 (LLVM 15.0.6), Vulkan 1.3.230"
std::string device_line(const engine::Context& ctx);

// The host's CPU, "AMD EPYC, 2 hardware threads": the model name of /proc/cpuinfo ("unknown" where
// there is none) and std::thread::hardware_concurrency(). On a software driver (lavapipe) it is the
// device that did the work, and timings from different hosts are not comparable.
std::string host_cpu();

}  // namespace qtrace::cli

namespace qtrace::cli {
// The exit code of a failure: kExitUsage for bad input (options, scene files, outputs, no device,
// shader compile errors), kExitFailure for everything else (a failed Vulkan call, a bug).
int exit_code_for(const std::exception& e);

// With validation on, any validation message turns success into failure (exit 1), so scripted
// runs and CLI tests cannot pass over a validation error.
int finish(const engine::Context& ctx, int code = kExitOk);
}  // namespace qtrace::cli
