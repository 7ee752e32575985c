#include "cli_common.hpp"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <algorithm>
#include <sstream>
#include <string_view>
#include <thread>
#include <vector>

namespace qtrace::cli {
namespace {

double parse_number(const std::string& text, const std::string& option) {
  double v = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v))
    throw UsageError(option + ": '" + text + "' is not a finite number");
  return v;
}

}  // namespace

Size2 parse_size(const std::string& text, const std::string& option) {
  auto x = text.find('x');
  if (x == std::string::npos) throw UsageError(option + ": expected WIDTHxHEIGHT, got '" + text + "'");
  auto parse_int = [&](const std::string& s) {
    int v = 0;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
      throw UsageError(option + ": expected WIDTHxHEIGHT, got '" + text + "'");
    return v;
  };
  Size2 size{parse_int(text.substr(0, x)), parse_int(text.substr(x + 1))};
  if (size.width < 1 || size.height < 1 || size.width > 16384 || size.height > 16384)
    throw UsageError(option + ": width and height must be in 1..16384, got '" + text + "'");
  return size;
}

glm::dvec3 parse_vec3(const std::string& text, const std::string& option) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) parts.push_back(part);
  if (parts.size() != 3) throw UsageError(option + ": expected x,y,z, got '" + text + "'");
  return {parse_number(parts[0], option), parse_number(parts[1], option), parse_number(parts[2], option)};
}

std::vector<render::Method> parse_methods(const std::string& text, const std::string& option, bool ground_truth) {
  try {
    return render::parse_method_list(text, ground_truth);
  } catch (const std::invalid_argument& e) {
    throw UsageError(option + ": " + e.what());
  }
}

render::RenderSettings scene_settings(const scene::Scene& scene, Size2 size, int iterations) {
  render::validate_iterations(iterations);
  render::RenderSettings s;
  s.width = std::uint32_t(size.width);
  s.height = std::uint32_t(size.height);
  s.max_iterations = std::uint32_t(iterations);
  s.camera = scene::camera_or_default(scene);
  return s;
}

void add_prune_options(CLI::App& cmd, PruneCli& prune, bool list) {
  cmd.add_option("--prune", prune.modes,
                 std::string("per-region pruning: 'on' evaluates, in each cell of a grid over the scene, only the part "
                             "of the scene that can matter there; 'off' evaluates the whole scene everywhere (the ground "
                             "truth always does)") +
                     (list ? "; 'on,off' measures both" : ""))
      ->capture_default_str();
  const scene::PruneSettings automatic = scene::auto_prune_settings();
  cmd.add_option("--prune-res", prune.resolution,
                 fmt::format("pruning grid: cells along the scene box's longest axis (1..256), or 'auto': {0}, or {1} "
                             "for a crowded scene (its cells near the surface keep more than {2} primitives on average "
                             "at {0}) if that grid holds at most 2^20 cells",
                             automatic.resolution, automatic.crowded_resolution, automatic.crowded_primitives))
      ->capture_default_str();
  cmd.add_option("--prune-min", prune.min_primitives,
                 "scenes with fewer primitives are evaluated inline even with --prune on (the interpreter's fixed cost "
                 "outweighs what pruning saves there)")
      ->capture_default_str();
  cmd.add_option("--prune-field-min", prune.field_min_primitives,
                 "the quadric field's build evaluates scenes with fewer primitives unpruned even with --prune on (its "
                 "rays do little else, so the interpreter's fixed cost weighs more there than in a render)")
      ->capture_default_str();
  cmd.add_option("--prune-mode", prune.mode,
                 "how the pruned scene reaches the shader: 'tape' (per-cell instruction tapes and an interpreter) or "
                 "'guards' (the inlined scene, each primitive guarded by its cell's mask; scenes that are inlined only)")
      ->capture_default_str();
}

render::PruneMode parse_prune_mode(const PruneCli& prune) {
  if (prune.mode == "tape") return render::PruneMode::tape;
  if (prune.mode == "guards") return render::PruneMode::guards;
  throw UsageError("--prune-mode: 'tape' or 'guards', got '" + prune.mode + "'");
}

namespace {

// A choice between two words (`no`, `yes`), or with `list` a comma-separated list of them; each mode
// once, in the order given.
std::vector<bool> parse_two_way(const std::string& text, const std::string& option, const char* no, const char* yes,
                                bool list) {
  const std::string expected = "'" + std::string(no) + "' or '" + yes + "'" + (list ? " or a list of them" : "");
  std::vector<bool> modes;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item != no && item != yes) throw UsageError(option + ": " + expected + ", got '" + text + "'");
    const bool on = item == yes;
    if (std::find(modes.begin(), modes.end(), on) == modes.end()) modes.push_back(on);
  }
  if (modes.empty() || (!list && text.find(',') != std::string::npos))
    throw UsageError(option + ": " + expected + ", got '" + text + "'");
  return modes;
}

}  // namespace

std::vector<bool> parse_prune_modes(const std::string& text, bool list) {
  return parse_two_way(text, "--prune", "off", "on", list);
}

std::vector<bool> parse_start_modes(const std::string& text, bool list) {
  return parse_two_way(text, "--start", "box", "camera", list);
}

void add_start_option(CLI::App& cmd, std::string& start, bool list) {
  cmd.add_option("--start", start,
                 std::string("where rays start marching: 'box' (their entry into the scene's bounding box) or 'camera' "
                             "(the eye, as in the quadric tracing paper)") +
                     (list ? "; 'box,camera' measures both" : ""))
      ->capture_default_str();
}

render::PruneOptions prune_options(const PruneCli& prune, bool build) {
  if (prune.min_primitives < 0) throw UsageError("--prune-min: must be at least 0");
  if (prune.field_min_primitives < 0) throw UsageError("--prune-field-min: must be at least 0");
  render::PruneOptions p;
  p.build = build;
  if (prune.resolution == "auto") {
    p.grid = scene::auto_prune_settings();
  } else {
    int cells = 0;
    const char* end = prune.resolution.data() + prune.resolution.size();
    const auto [ptr, ec] = std::from_chars(prune.resolution.data(), end, cells);
    if (ec != std::errc() || ptr != end || cells < 1 || cells > 256)
      throw UsageError("--prune-res: 'auto' or a number in 1..256, got '" + prune.resolution + "'");
    p.grid.resolution = cells;
  }
  p.min_primitives = prune.min_primitives;
  p.field_min_primitives = prune.field_min_primitives;
  p.guards = parse_prune_mode(prune) == render::PruneMode::guards;
  return p;
}

void add_engine_options(CLI::App& cmd, EngineOptions& opts) {
  cmd.add_option("--device", opts.device, "Vulkan device index (see `qtrace devices`); default: QTRACE_DEVICE or the best GPU, else lavapipe")
      ->check(CLI::NonNegativeNumber);
  cmd.add_flag("--validation", opts.validation, "enable VK_LAYER_KHRONOS_validation (also QTRACE_VALIDATION=1)");
}

void add_quiet_option(CLI::App& cmd, bool& quiet) {
  cmd.add_flag("--quiet", quiet, "no progress line on stderr (one is drawn only when stderr is a terminal)");
}

std::unique_ptr<engine::Context> make_context(const EngineOptions& opts) {
  engine::ContextOptions o;
  o.validation = opts.validation;
  if (opts.device >= 0) o.device_index = opts.device;
  return std::make_unique<engine::Context>(o);
}

std::string device_line(const engine::Context& ctx) {
  const auto& i = ctx.info();
  return i.name + " / " + i.driver + ", Vulkan " + i.api_version;
}

std::string host_cpu() {
  std::string model = "unknown";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const auto first = line.find_first_not_of(" \t", colon + 1);
    if (first == std::string::npos) continue;
    model.clear();
    for (char c : line.substr(first))  // printable ASCII without quotes and commas: safe in CSV and Markdown
      model += (c < 32 || c > 126 || c == '"' || c == ',' || c == '|') ? ' ' : c;
    while (!model.empty() && model.back() == ' ') model.pop_back();
    break;
  }
  const unsigned threads = std::thread::hardware_concurrency();
  return threads > 0 ? model + ", " + std::to_string(threads) + " hardware threads" : model;
}

}  // namespace qtrace::cli

#include "engine/error.hpp"
#include "interrupt.hpp"
#include "image_io.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "render/quadric_field.hpp"
#include "render/settings.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::cli {
int exit_code_for(const std::exception& e) {
  if (dynamic_cast<const Interrupted*>(&e)) return kExitInterrupted;
  const bool bad_input = dynamic_cast<const UsageError*>(&e) || dynamic_cast<const scene::InputError*>(&e) ||
                         dynamic_cast<const io::OutputError*>(&e) || dynamic_cast<const render::SettingsError*>(&e) ||
                         dynamic_cast<const engine::NoDeviceError*>(&e) || dynamic_cast<const engine::NoDisplayError*>(&e) ||
                         dynamic_cast<const engine::ShaderCompileError*>(&e);
  return bad_input ? kExitUsage : kExitFailure;
}

int finish(const engine::Context& ctx, int code) {
  if (ctx.validation_enabled()) {
    auto messages = ctx.validation_messages();
    if (!messages.empty()) {
      std::fprintf(stderr, "qtrace: %zu Vulkan validation message(s); failing\n", messages.size());
      return code == kExitOk ? kExitFailure : code;
    }
  }
  return code;
}
void require_extension(const std::string& path, const char* ext, const char* option) {
  if (path.empty()) return;
  if (std::filesystem::path(path).extension() != ext)
    throw UsageError(std::string(option) + ": '" + path + "' must end in " + ext);
  if (std::string_view(ext) == ".png" || std::string_view(ext) == ".exr") require_image_files(option);
}

void require_image_files(const char* option) {
  if (!io::image_files_available()) throw UsageError(std::string(option) + ": " + io::kNoImageFiles);
}

render::FieldProgress field_progress(Progress& progress, std::string prefix) {
  double first_done = 0;       // progress.elapsed_s() when the first chunk was done
  std::size_t first_count = 0;  // the layers it held (0: not yet)
  bool estimated = false;
  return [&progress, prefix = std::move(prefix), first_done, first_count, estimated](std::size_t done,
                                                                                     std::size_t total) mutable {
    check_interrupted();
    const double now = progress.elapsed_s();
    // The expected cost, once it can be measured (from the second chunk on; the first, one layer,
    // includes warm-up effects), on stderr whether or not it is a terminal, when it is long.
    if (first_count == 0) {
      first_done = now;
      first_count = done;
    } else if (!estimated && done > first_count && done < total) {
      estimated = true;
      const double remaining = (now - first_done) / double(done - first_count) * double(total - done);
      if (remaining > 10) {
        progress.finish();
        std::fprintf(stderr, "qtrace: %s: the quadric field build needs about %s more (%zu layers of grid points, "
                     "measured on the first ones); Ctrl-C cancels, --field-rays and --field-res reduce it\n",
                     prefix.c_str(), Progress::format_seconds(remaining).c_str(), total);
      }
    }
    progress.update(prefix + " | quadric field: " + std::to_string(done) + "/" + std::to_string(total) + " layers | " +
                    Progress::format_seconds(now));
  };
}

}  // namespace qtrace::cli
