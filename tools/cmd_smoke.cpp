// `qtrace smoke`: the compute path end to end without a scene. A test pattern is written by a
// compute shader into an rgba32f storage image, timed with timestamp queries, read back, and
// written as PNG and EXR.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "buffer.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "image.hpp"
#include "image_io.hpp"
#include "pipeline.hpp"
#include "shader_compiler.hpp"
#include "timestamps.hpp"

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
      io::check_output_path(opts->png);
      if (!opts->exr.empty()) io::check_output_path(opts->exr);
      auto ctx = make_context(opts->engine);

      auto spirv = engine::compile_compute({"test_pattern.comp", {}, {}});
      engine::ComputePipeline pipeline(*ctx, spirv, {{{0, vk::DescriptorType::eStorageImage}}, 16, {}});
      engine::Image image(*ctx, {std::uint32_t(size.width), std::uint32_t(size.height), 1});
      pipeline.set_storage_image(0, image);
      const std::uint32_t push[4] = {std::uint32_t(size.width), std::uint32_t(size.height), 0, 0};
      engine::TimestampQueries stamps(*ctx, 2);
      auto dispatch = [&] {
        ctx->submit_and_wait([&](vk::CommandBuffer cb) {
          stamps.reset(cb);
          stamps.stamp(cb, 0);
          pipeline.dispatch(cb, (size.width + 7) / 8, (size.height + 7) / 8, 1, std::as_bytes(std::span(push)));
          stamps.stamp(cb, 1);
        });
        return stamps.ms(0, 1);
      };
      const double first_ms = dispatch();  // includes lavapipe's JIT
      const double ms = dispatch();

      auto texels = image.download_as<float>();
      std::vector<std::uint8_t> rgba(texels.size());
      std::transform(texels.begin(), texels.end(), rgba.begin(),
                     [](float v) { return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); });
      io::write_png_rgba8(opts->png, size.width, size.height, rgba);
      if (!opts->exr.empty()) io::write_exr(opts->exr, size.width, size.height, {"R", "G", "B", "A"}, texels);
      std::printf("smoke: %dx%d test pattern, GPU %.3f ms (first dispatch incl. JIT %.3f ms) on %s\n", size.width,
                  size.height, ms, first_ms, device_line(*ctx).c_str());
      std::printf("wrote %s%s%s\n", opts->png.c_str(), opts->exr.empty() ? "" : " and ", opts->exr.c_str());
      return finish(*ctx);
    };
  });
}

}  // namespace qtrace::cli
