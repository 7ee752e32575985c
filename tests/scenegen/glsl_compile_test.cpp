// Every generated scene.glsl compiles with glslang through the engine's own compiler path
// (engine/shader_compiler.hpp: embedded glsl/ library + the scene as a virtual file), in float and,
// with QTRACE_FLOAT64, in double. No GPU is needed.
#include <chrono>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "engine/error.hpp"
#include "scenegen/glsl_emitter.hpp"
#include "scenegen/scene.hpp"
#include "engine/shader_compiler.hpp"
#include "test_util.hpp"

namespace qtrace::scenegen_test {
namespace {

engine::CompileRequest request(const std::string& glsl, bool float64) {
  engine::CompileRequest r;
  r.entry_file = "tests/scene_compile.comp";
  if (float64) r.defines.emplace_back("QTRACE_FLOAT64", "1");
  r.virtual_files["scene.glsl"] = glsl;
  return r;
}

TEST(scenegenCompile, EveryShippedSceneCompiles) {
  for (const auto& path : shipped_scenes()) {
    SCOPED_TRACE(path.string());
    const scene::Scene s = scene::load_scene(path);
    scene::EmitStats emit;
    const std::string glsl = scene::emit_glsl(s, &emit);
    for (bool float64 : {false, true}) {
      engine::CompileStats stats;
      std::vector<std::uint32_t> spirv;
      try {
        spirv = engine::compile_compute(request(glsl, float64), &stats);
      } catch (const engine::ShaderCompileError& e) {
        ADD_FAILURE() << (float64 ? "double" : "float") << " pass: " << e.what();
        continue;
      }
      EXPECT_GT(spirv.size(), 5u);
      if (s.primitive_count >= 500) {
        std::printf("[ compile  ] %s (%d primitives, %s): emit %.2f ms, %zu bytes; glslang %.1f ms, %zu SPIR-V words\n",
                    path.filename().string().c_str(), s.primitive_count, float64 ? "float + double" : "float",
                    emit.milliseconds, emit.bytes, stats.milliseconds, stats.spirv_words);
      }
    }
  }
}

TEST(scenegenCompile, FloatPassNeedsNoFloat64) {
  // The float pass must not need shaderFloat64: R(x) folds the double literal to a float constant.
  const std::string glsl = scene::emit_glsl(scene::load_scene(source_dir() / "scenes/demo.json"));
  const auto spirv = engine::compile_compute(request(glsl, false));
  // OpCapability (17) Float64 (10): word (2 << 16 | 17) followed by 10.
  for (std::size_t i = 5; i + 1 < spirv.size(); ++i) {
    ASSERT_FALSE(spirv[i] == ((2u << 16) | 17u) && spirv[i + 1] == 10u) << "Float64 capability in the float pass";
  }
  const auto spirv64 = engine::compile_compute(request(glsl, true));
  bool has64 = false;
  for (std::size_t i = 5; i + 1 < spirv64.size(); ++i) has64 = has64 || (spirv64[i] == ((2u << 16) | 17u) && spirv64[i + 1] == 10u);
  EXPECT_TRUE(has64);
}

TEST(scenegenCompile, BrokenSceneFails) {
  // The virtual scene.glsl is what gets compiled: a broken one fails with glslang's log.
  EXPECT_THROW(engine::compile_compute(request("real sdf(rvec3 p) { return undefined_thing; }\n", false)),
               engine::ShaderCompileError);
}

}  // namespace
}  // namespace qtrace::scenegen_test
