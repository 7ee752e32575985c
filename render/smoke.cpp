#include "smoke.hpp"

#include "engine/image.hpp"
#include "engine/pipeline.hpp"
#include "engine/shader_compiler.hpp"
#include "engine/timestamps.hpp"

namespace qtrace::render {

TestPattern render_test_pattern(const engine::Context& ctx, std::uint32_t width, std::uint32_t height) {
  using namespace engine;
  const auto spirv = compile_compute({"test_pattern.comp", {}, {}});
  ComputePipeline pipeline(ctx, spirv, {{{0, vk::DescriptorType::eStorageImage}}, 16, {}});
  Image image(ctx, {width, height, 1});
  pipeline.set_storage_image(0, image);
  const std::uint32_t push[4] = {width, height, 0, 0};
  TimestampQueries stamps(ctx, 2);
  auto dispatch = [&] {
    ctx.submit_and_wait([&](vk::CommandBuffer cb) {
      stamps.reset(cb);
      stamps.stamp(cb, 0);
      pipeline.dispatch(cb, (width + 7) / 8, (height + 7) / 8, 1, std::as_bytes(std::span(push)));
      stamps.stamp(cb, 1);
    });
    return stamps.ms(0, 1);
  };
  TestPattern out{width, height, {}, 0, 0};
  out.first_ms = dispatch();
  out.ms = dispatch();
  out.rgba = image.download_as<float>();
  return out;
}

}  // namespace qtrace::render
