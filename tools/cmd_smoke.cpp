// `qtrace smoke`: the compute path end to end without a scene (render/smoke.hpp): the test pattern,
// read back and written as PNG and EXR.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "image_io.hpp"
#include "render/smoke.hpp"

namespace qtrace::cli {

void add_smoke_command(CLI::App& app, Run& run) {
  struct Options {
    std::string png = "smoke.png", exr, size = "256x256";
    EngineOptions engine;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("smoke", "Render a built-in test pattern through the compute path (PNG + EXR)");
  cmd->add_option("-o,--output", opts->png, "PNG output (8-bit RGBA)");
  cmd->add_option("--exr", opts->exr, "EXR output (float32 R,G,B,A)");
  cmd->add_option("--size", opts->size, "image size WxH");
  add_engine_options(*cmd, opts->engine);
  cmd->callback([opts, &run] {
    run = [opts] {
      const Size2 size = parse_size(opts->size, "--size");
      require_image_files("smoke");
      io::check_output_path(opts->png);
      if (!opts->exr.empty()) io::check_output_path(opts->exr);
      auto ctx = make_context(opts->engine);
      const auto pattern = render::render_test_pattern(*ctx, std::uint32_t(size.width), std::uint32_t(size.height));
      std::vector<std::uint8_t> rgba(pattern.rgba.size());
      std::transform(pattern.rgba.begin(), pattern.rgba.end(), rgba.begin(),
                     [](float v) { return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); });
      io::write_png_rgba8(opts->png, size.width, size.height, rgba);
      if (!opts->exr.empty()) io::write_exr(opts->exr, size.width, size.height, {"R", "G", "B", "A"}, pattern.rgba);
      std::printf("smoke: %dx%d test pattern, GPU %.3f ms (first dispatch incl. JIT %.3f ms) on %s\n", size.width,
                  size.height, pattern.ms, pattern.first_ms, device_line(*ctx).c_str());
      std::printf("wrote %s%s%s\n", opts->png.c_str(), opts->exr.empty() ? "" : " and ", opts->exr.c_str());
      return finish(*ctx);
    };
  });
}

}  // namespace qtrace::cli
