// The same scene and options give the same files, byte for byte: every output of `qtrace render`
// (colour PNG, --depth, --normal and --aov EXR) for every method, across runs and across tile sizes
// (one dispatch per tile), with the quadric field built on the GPU, and with pruning on (--prune-min
// lowered for this small scene) and off. A render is a pure function of its inputs; a race in the
// field build (its k is a min over the rays, taken with an atomic min, which is order-free) or a
// timestamp in a file header would break that, as OpenImageIO's EXR capture date once did. And the
// timed frames, which use a pipeline variant without the outputs' code, trace exactly what the frame
// with outputs traced.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_fixture.hpp"
#include "render/method.hpp"
#include "render/renderer.hpp"
#include "render/scene_shader.hpp"
#include "run_cli.hpp"
#include "scenegen/scene.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;
using test::run_qtrace;

// 24 primitives (below the defaults --prune-min 28 and --prune-field-min 32, which the pruned runs
// lower so that the render and the field's build are pruned) in a loose 4 x 3 x 2 lattice, mixed kinds.
std::string lattice_scene() {
  std::string children;
  for (int i = 0; i < 24; ++i) {
    const int x = i % 4, y = (i / 4) % 3, z = i / 12;
    const char* prim[] = {R"({"type": "sphere", "r": 0.4})", R"({"type": "box", "size": [0.6, 0.5, 0.7]})",
                          R"({"type": "cylinder", "r": 0.3, "h": 0.8, "axis": "y"})",
                          R"({"type": "torus", "R": 0.3, "r": 0.1, "axis": "x"})"};
    children += std::string(i ? ",\n" : "") + R"({"type": "translate", "v": [)" + std::to_string(1.1 * x) + ", " +
                std::to_string(1.1 * y) + ", " + std::to_string(1.1 * z) + R"(], "children": [)" + prim[(i * 7) % 4] + "]}";
  }
  return R"({"qtrace_scene": 1, "root": {"type": "union", "children": [)" + children + "]}}";
}

struct Run {
  std::string tile;
  std::string folder;
};

// Renders `scene` with every method once per run and compares every output file with the first run's.
void expect_identical_outputs(const std::string& scene, const std::vector<std::string>& extra, const std::string& tag) {
  // 512 covers the image with one tile; 13 leaves partial 8 x 8 work groups at every tile edge.
  const std::vector<Run> runs = {{"512", test::temp_dir(tag + "-a")}, {"512", test::temp_dir(tag + "-b")},
                                 {"13", test::temp_dir(tag + "-c")}};
  for (const Run& run : runs) {
    std::vector<std::string> args = {"render", scene, "--method", "all", "--size", "64x48", "--iterations", "48",
                                     "--repeat", "1", "--tile", run.tile, "--field-res", "10", "--field-rays", "200",
                                     "-o", run.folder + "/c.png", "--depth", run.folder + "/d.exr", "--normal",
                                     run.folder + "/n.exr", "--aov", run.folder + "/a.exr"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = run_qtrace(args);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  int compared = 0;
  for (const auto& info : render::methods()) {
    for (const char* output : {"c-%.png", "d-%.exr", "n-%.exr", "a-%.exr"}) {
      std::string name = output;
      name.replace(name.find('%'), 1, info.name);
      const std::string first = test::read_file(fs::path(runs[0].folder) / name);
      ASSERT_FALSE(first.empty()) << name;
      for (std::size_t i = 1; i < runs.size(); ++i) {
        EXPECT_TRUE(test::read_file(fs::path(runs[i].folder) / name) == first)
            << tag << ": " << name << " differs between run 1 (tile " << runs[0].tile << ") and run " << i + 1
            << " (tile " << runs[i].tile << ")";
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, int(render::methods().size()) * 4 * 2);
}

TEST(Determinism, EveryOutputOfEveryMethodIsTheSameAcrossRunsAndTileSizes) {
  const auto dir = test::temp_dir("determinism-scene");
  std::ofstream(dir + "/s.json") << R"({"qtrace_scene": 1, "camera": {"eye": [3, 2.5, 4], "target": [0, 0.2, 0]},
 "root": {"type": "smooth_union", "k": 0.3, "children": [{"type": "sphere", "r": 1, "color": [0.9, 0.3, 0.2]},
  {"type": "translate", "v": [1.2, -0.3, 0.2], "children": [{"type": "box", "size": [0.8, 0.8, 0.8]}]},
  {"type": "translate", "v": [-0.9, 0.2, -0.4], "children": [{"type": "cylinder", "r": 0.35, "h": 1.6}]}]}})";
  expect_identical_outputs(dir + "/s.json", {}, "determinism-small");
}

TEST(Determinism, PrunedAndUnprunedRendersAreTheSameAcrossRunsAndTileSizes) {
  const auto dir = test::temp_dir("determinism-lattice");
  std::ofstream(dir + "/lattice.json") << lattice_scene();
  expect_identical_outputs(dir + "/lattice.json", {"--prune", "on", "--prune-min", "20", "--prune-field-min", "20"},
                           "determinism-prune-on");
  expect_identical_outputs(dir + "/lattice.json", {"--prune", "off"}, "determinism-prune-off");
}

// The warm-up writes the AOV image with the variant that has outputs (normals, shading, leaves
// count); a timed frame runs the trace-only variant, which writes the depth alone into an image of
// its own. Its depth must be the AOV's, bit for bit, for every method, pruned and inlined: else the
// timed frames would time another trace than the one the outputs and the accuracy figures come
// from. The AOV image itself is left as the warm-up wrote it.
class TimedFrames : public test::GpuTest {};

TEST_F(TimedFrames, TraceExactlyWhatTheFrameWithOutputsTraced) {
  const auto dir = test::temp_dir("timed-frames");
  std::ofstream(dir + "/lattice.json") << lattice_scene();
  const scene::Scene sc = scene::load_scene(dir + "/lattice.json");
  render::PruneOptions forced;
  forced.min_primitives = 0;
  forced.field_min_primitives = 0;
  const render::SceneShader shader = render::scene_shader(sc, forced);
  int compared = 0;
  for (bool prune : {false, true}) {
    for (const auto& info : render::methods()) {
      render::RenderSettings s;
      s.method = info.method;
      s.width = 48;
      s.height = 32;
      s.max_iterations = 48;
      s.camera = scene::camera_or_default(sc);
      s.prune = prune;
      s.field.resolution = 10;
      s.field.rays = 200;
      render::Renderer renderer(ctx(), shader, s);
      renderer.warm_up();
      const std::vector<float> with_outputs = renderer.download_aov();
      renderer.timed_frame();
      const std::vector<float> timed_depth = renderer.download_timed_depth();
      ASSERT_EQ(with_outputs.size(), 4 * timed_depth.size());
      int differ = 0, misses = 0;
      for (std::size_t i = 0; i < timed_depth.size(); ++i) {
        differ += std::memcmp(&with_outputs[4 * i], &timed_depth[i], sizeof(float)) != 0;
        misses += std::isinf(timed_depth[i]);
      }
      EXPECT_EQ(differ, 0) << info.name << (prune ? ", pruned" : ", inlined") << ": depths that differ";
      EXPECT_GT(misses, 0) << info.name;  // the scene does not fill the image: both kinds of pixel occur
      EXPECT_LT(misses, int(timed_depth.size())) << info.name;
      EXPECT_EQ(renderer.download_aov(), with_outputs) << info.name << ": the timed frame wrote the AOV image";
      const bool pruned = prune && !render::is_ground_truth(info.method);  // the reference never is
      EXPECT_EQ(renderer.result().eval, pruned ? render::SceneEval::pruned : render::SceneEval::inline_glsl) << info.name;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 2 * int(render::methods().size()));
}

}  // namespace
}  // namespace qtrace
