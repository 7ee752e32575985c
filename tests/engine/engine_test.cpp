// Engine tests on lavapipe with validation on: storage images filled by compute shaders and
// compared texel by texel with the same function on the CPU, timestamps, device selection.
#include <bit>
#include <cmath>
#include <span>

#include <gtest/gtest.h>

#include "engine/buffer.hpp"
#include "gpu_fixture.hpp"
#include "engine/image.hpp"
#include "engine/pipeline.hpp"
#include "engine/shader_compiler.hpp"
#include "engine/timestamps.hpp"

namespace qtrace {
namespace {

using test::GpuTest;

// CPU copies of glsl/tests/pattern.glsl. Only exactly rounded float operations, so the GPU
// result must match bit for bit.
std::array<float, 4> pattern_2d(std::uint32_t x, std::uint32_t y, std::uint32_t w, std::uint32_t h) {
  float u = (float(x) + 0.5f) / float(w);
  float v = (float(y) + 0.5f) / float(h);
  float checker = float(((x / 8u) + (y / 8u)) & 1u);
  return {u, v, 0.25f + 0.5f * checker, 1.0f};
}
std::array<float, 4> pattern_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint32_t w, std::uint32_t h,
                                std::uint32_t d) {
  return {float(x) / float(w), float(y) / float(h), float(z) / float(d), float(x + 2u * y + 3u * z)};
}

TEST_F(GpuTest, Fills2DStorageImageLikeTheCpu) {
  const std::uint32_t w = 77, h = 45;  // not multiples of the 8x8 group: edges must be guarded
  auto spirv = engine::compile_compute({"test_pattern.comp", {}, {}});
  engine::ComputePipeline pipeline(ctx(), spirv, {{{0, vk::DescriptorType::eStorageImage}}, 16, {}});
  engine::Image image(ctx(), {w, h, 1});
  pipeline.set_storage_image(0, image);
  const std::uint32_t push[4] = {w, h, 0, 0};
  ctx().submit_and_wait([&](vk::CommandBuffer cb) {
    pipeline.dispatch(cb, (w + 7) / 8, (h + 7) / 8, 1, std::as_bytes(std::span(push)));
  });
  auto texels = image.download_as<float>();
  ASSERT_EQ(texels.size(), std::size_t(w) * h * 4);
  int mismatches = 0;
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) {
      auto want = pattern_2d(x, y, w, h);
      for (int c = 0; c < 4; ++c) mismatches += texels[(std::size_t(y) * w + x) * 4 + c] != want[c];
    }
  EXPECT_EQ(mismatches, 0);
}

TEST_F(GpuTest, Fills3DStorageImageLikeTheCpu) {
  const std::uint32_t w = 13, h = 9, d = 7;
  auto spirv = engine::compile_compute({"tests/fill_3d.comp", {}, {}});
  engine::ComputePipeline pipeline(ctx(), spirv, {{{0, vk::DescriptorType::eStorageImage}}, 16, {}});
  engine::Image image(ctx(), {w, h, d});
  pipeline.set_storage_image(0, image);
  const std::uint32_t push[4] = {w, h, d, 0};
  ctx().submit_and_wait([&](vk::CommandBuffer cb) {
    pipeline.dispatch(cb, (w + 3) / 4, (h + 3) / 4, (d + 3) / 4, std::as_bytes(std::span(push)));
  });
  auto texels = image.download_as<float>();
  ASSERT_EQ(texels.size(), std::size_t(w) * h * d * 4);
  int mismatches = 0;
  for (std::uint32_t z = 0; z < d; ++z)
    for (std::uint32_t y = 0; y < h; ++y)
      for (std::uint32_t x = 0; x < w; ++x) {
        auto want = pattern_3d(x, y, z, w, h, d);
        for (int c = 0; c < 4; ++c) mismatches += texels[((std::size_t(z) * h + y) * w + x) * 4 + c] != want[c];
      }
  EXPECT_EQ(mismatches, 0);
}

TEST_F(GpuTest, ImageUploadDownloadRoundTrip) {
  engine::Image image(ctx(), {5, 3, 2, vk::Format::eR32Uint});
  std::vector<std::uint32_t> values(5 * 3 * 2);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::uint32_t(i * 2654435761u);
  image.upload(std::as_bytes(std::span(values)));
  EXPECT_EQ(image.download_as<std::uint32_t>(), values);
}

TEST_F(GpuTest, BufferRoundTripThroughDeviceLocalMemory) {
  engine::Buffer buffer(ctx(), 64 * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer, engine::MemoryKind::device_local);
  std::vector<float> values(64);
  for (int i = 0; i < 64; ++i) values[i] = float(i) * 0.25f - 3.0f;
  buffer.upload_values(std::span<const float>(values));
  EXPECT_EQ(buffer.download_as<float>(), values);
}

TEST_F(GpuTest, TimestampsOfARealDispatchArePositiveAndPlausible) {
  const std::uint32_t w = 128, h = 128;
  auto spirv = engine::compile_compute({"test_pattern.comp", {}, {}});
  engine::ComputePipeline pipeline(ctx(), spirv, {{{0, vk::DescriptorType::eStorageImage}}, 16, {}});
  engine::Image image(ctx(), {w, h, 1});
  pipeline.set_storage_image(0, image);
  engine::TimestampQueries stamps(ctx(), 2);
  const std::uint32_t push[4] = {w, h, 0, 0};
  for (int run = 0; run < 2; ++run) {
    ctx().submit_and_wait([&](vk::CommandBuffer cb) {
      stamps.reset(cb);
      stamps.stamp(cb, 0);
      pipeline.dispatch(cb, w / 8, h / 8, 1, std::as_bytes(std::span(push)));
      stamps.stamp(cb, 1);
    });
  }
  const double ms = stamps.ms(0, 1);
  EXPECT_GT(ms, 0.0);
  EXPECT_LT(ms, 10'000.0);  // a 128x128 fill cannot take 10 s: a unit or wrap bug would
  EXPECT_GT(ctx().info().timestamp_period_ns, 0.0);
  EXPECT_GT(ctx().info().timestamp_valid_bits, 0u);
}

TEST(Timestamps, PeriodConversion) {
  EXPECT_DOUBLE_EQ(engine::timestamp_delta_ms(1000, 3'001'000, 1.0, 64), 3.0);
  EXPECT_DOUBLE_EQ(engine::timestamp_delta_ms(0, 1'000'000, 52.08, 64), 52.08);
  EXPECT_DOUBLE_EQ(engine::timestamp_delta_ms(5, 5, 1.0, 64), 0.0);
}

TEST(Timestamps, WrapAroundIsMaskedToValidBits) {
  // 36 valid bits: the counter wraps from 2^36 - 100 to 50, i.e. 150 ticks.
  const std::uint64_t top = (std::uint64_t(1) << 36);
  EXPECT_DOUBLE_EQ(engine::timestamp_delta_ms(top - 100, 50, 1e6, 36), 150.0);
  // Garbage above the valid bits is ignored.
  EXPECT_DOUBLE_EQ(engine::timestamp_delta_ms((0xABCull << 36) | 10, (0x123ull << 36) | 30, 1e6, 36), 20.0);
  // 64 valid bits: plain unsigned wrap.
  EXPECT_DOUBLE_EQ(engine::timestamp_delta_ms(~std::uint64_t(0) - 1, 3, 1e6, 64), 5.0);
}

TEST(DeviceSelection, PrefersDiscreteThenIntegratedThenCpu) {
  std::vector<engine::DeviceCandidate> c(3);
  c[0] = {0, "cpu", "CPU", "", 0, {}};
  c[1] = {1, "igpu", "integrated GPU", "", 0, {}};
  c[2] = {2, "dgpu", "discrete GPU", "", 0, {"no compute queue with timestamp support (timestampValidBits = 0)"}};
  EXPECT_EQ(engine::choose_device(c, std::nullopt), 1u);  // the discrete one is rejected
  c[2].rejections.clear();
  EXPECT_EQ(engine::choose_device(c, std::nullopt), 2u);
  EXPECT_EQ(engine::choose_device(c, 0), 0u);               // an explicit index wins
  EXPECT_EQ(engine::choose_device(c, 7), std::nullopt);     // out of range
  c[0].rejections = {"hidden"};
  EXPECT_EQ(engine::choose_device(c, 0), std::nullopt);     // an explicit but rejected device
}

TEST(DeviceSelection, HiddenDevicesGiveAMessageListingEachDevice) {
  // Set for this test only: the guard unsets it however the test leaves (a failed ASSERT or FAIL
  // returns early), so later tests in this process see their devices.
  struct HideDevices {
    HideDevices() { ::setenv("QTRACE_HIDE_DEVICES", "1", 1); }
    ~HideDevices() { ::unsetenv("QTRACE_HIDE_DEVICES"); }
  } hide;
  try {
    engine::Context ctx;
    FAIL() << "expected NoDeviceError";
  } catch (const engine::NoDeviceError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("no usable Vulkan device"), std::string::npos) << what;
    EXPECT_NE(what.find("hidden by QTRACE_HIDE_DEVICES"), std::string::npos) << what;
    EXPECT_NE(what.find("[0]"), std::string::npos) << what;
  }
}

// The messenger really counts: a deliberately invalid call must be reported.
TEST(Validation, MessengerReportsAnInvalidCall) {
  engine::ContextOptions options;
  options.validation = true;
  engine::Context ctx(options);
  vk::SamplerCreateInfo info;
  info.anisotropyEnable = VK_TRUE;  // samplerAnisotropy was not enabled: VUID-VkSamplerCreateInfo-anisotropyEnable-01070
  info.maxAnisotropy = 4.0f;
  { vk::raii::Sampler sampler(ctx.device(), info); }
  auto messages = ctx.validation_messages();
  ASSERT_FALSE(messages.empty());
  EXPECT_NE(messages.front().find("anisotropy"), std::string::npos) << messages.front();
}

}  // namespace
}  // namespace qtrace
