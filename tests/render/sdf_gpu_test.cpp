// GPU vs CPU: the generated GLSL of every shipped scene, evaluated in a compute shader at 10 000
// random points of its bounding box, matches scenegen's double-precision CPU reference within
// 1e-5 of the scene size. Together the shipped scenes use every node type (checked).
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "engine/buffer.hpp"
#include "scenegen/cpu_reference.hpp"
#include "gpu_fixture.hpp"
#include "engine/pipeline.hpp"
#include "render_util.hpp"
#include "engine/shader_compiler.hpp"

namespace qtrace {
namespace {

constexpr int kPoints = 10'000;
constexpr double kRelativeTolerance = 1e-5;

class SdfGpuTest : public test::GpuTest {};

TEST_F(SdfGpuTest, EveryShippedSceneMatchesTheCpuReference) {
  const bool f64 = ctx().info().float64;
  std::set<scene::NodeKind> kinds_seen;
  const auto scenes = test::shipped_scenes();
  ASSERT_GE(scenes.size(), 15u);
  for (const auto& path : scenes) {
    SCOPED_TRACE(path.string());
    scene::Scene sc = scene::load_scene(path);
    for (const auto& n : sc.nodes) kinds_seen.insert(n.kind);

    engine::CompileRequest request{"tests/sdf_eval.comp", {}, {{"scene.glsl", scene::emit_glsl(sc)}}};
    if (f64) request.defines.emplace_back("QTRACE_FLOAT64", "1");
    auto spirv = engine::compile_compute(request);
    engine::ComputePipeline pipeline(ctx(), spirv,
                                     {{{0, vk::DescriptorType::eStorageBuffer}, {1, vk::DescriptorType::eStorageBuffer}}, 16, {}});

    // Points uniformly in the box grown by a quarter of its size on each side (inside and outside).
    const glm::dvec3 size = sc.bounds.size();
    const glm::dvec3 lo = sc.bounds.lo - 0.25 * size, hi = sc.bounds.hi + 0.25 * size;
    std::mt19937_64 rng(std::hash<std::string>{}(path.filename().string()));
    std::vector<float> points(kPoints * 4);
    for (int i = 0; i < kPoints; ++i)
      for (int a = 0; a < 3; ++a)
        points[i * 4 + a] = float(std::uniform_real_distribution<double>(lo[a], hi[a])(rng));
    engine::Buffer in(ctx(), points.size() * 4, vk::BufferUsageFlagBits::eStorageBuffer, engine::MemoryKind::device_local);
    engine::Buffer out(ctx(), kPoints * 2 * 4, vk::BufferUsageFlagBits::eStorageBuffer, engine::MemoryKind::device_local);
    in.upload_values(std::span<const float>(points));
    pipeline.set_storage_buffer(0, in);
    pipeline.set_storage_buffer(1, out);
    const std::uint32_t push[4] = {kPoints, 0, 0, 0};
    ctx().submit_and_wait([&](vk::CommandBuffer cb) {
      pipeline.dispatch(cb, (kPoints + 63) / 64, 1, 1, std::as_bytes(std::span(push)));
    });
    auto values = out.download_as<float>();

    const double tol = kRelativeTolerance * sc.bounds.diagonal();
    double worst32 = 0, worst64 = 0;
    int bad32 = 0, bad64 = 0;
    for (int i = 0; i < kPoints; ++i) {
      const glm::dvec3 p(points[i * 4], points[i * 4 + 1], points[i * 4 + 2]);  // the exact float point
      const double want = scene::sdf(sc, p);
      const double e32 = std::abs(values[i * 2] - want), e64 = std::abs(values[i * 2 + 1] - want);
      worst32 = std::max(worst32, e32);
      worst64 = std::max(worst64, e64);
      bad32 += !(e32 <= tol);
      // float64 on the GPU, rounded to float32 for storage: half an ULP of the value plus slack.
      bad64 += !(e64 <= 1e-9 * sc.bounds.diagonal() + 6e-8 * std::abs(want));
    }
    EXPECT_EQ(bad32, 0) << "float32: worst error " << worst32 << " vs tolerance " << tol;
    if (f64) {
      EXPECT_EQ(bad64, 0) << "float64: worst error " << worst64;
    }
    std::printf("  %-28s %4d primitives: max |gpu32 - cpu| = %.3g (%.2g of the size)%s\n",
                path.filename().string().c_str(), sc.primitive_count, worst32, worst32 / sc.bounds.diagonal(),
                f64 ? (", max |gpu64 - cpu| = " + std::to_string(worst64)).c_str() : "");
  }
  for (const auto& info : scene::node_kinds())
    EXPECT_TRUE(kinds_seen.count(info.kind)) << "no shipped scene uses node type " << info.keyword;
}

}  // namespace
}  // namespace qtrace
