// glslang through the engine's own compiler: includes, failures with file and line, defines, cache.
#include <gtest/gtest.h>

#include "engine/shader_compiler.hpp"

namespace qtrace {
namespace {

const char* kMain = R"(#version 460
#extension GL_GOOGLE_include_directive : require
#include "gen.glsl"
layout(local_size_x = 1) in;
layout(binding = 0, std430) buffer Out { float v[]; } out_buf;
void main() { out_buf.v[0] = generated_value() + VALUE; }
)";

TEST(ShaderCompiler, ResolvesVirtualAndLibraryIncludes) {
  engine::CompileRequest r;
  r.entry_file = "main.comp";
  r.virtual_files = {{"main.comp", kMain},
                     {"gen.glsl", "#include \"render_interface.h\"\nfloat generated_value() { return float(QT_STATUS_HIT); }\n"}};
  r.defines = {{"VALUE", "2.0"}};
  auto spirv = engine::compile_compute(r);
  ASSERT_GT(spirv.size(), 5u);
  EXPECT_EQ(spirv[0], 0x07230203u);  // SPIR-V magic
}

TEST(ShaderCompiler, MissingIncludeNamesTheFile) {
  engine::CompileRequest r{"main.comp", {{"VALUE", "1.0"}}, {{"main.comp", kMain}}};
  try {
    engine::compile_compute(r);
    FAIL() << "expected ShaderCompileError";
  } catch (const engine::ShaderCompileError& e) {
    EXPECT_NE(std::string(e.what()).find("gen.glsl"), std::string::npos) << e.what();
  }
}

TEST(ShaderCompiler, SyntaxErrorReportsFileAndLine) {
  // Line 4 of the included file is broken.
  engine::CompileRequest r{"main.comp", {{"VALUE", "1.0"}},
                           {{"main.comp", kMain}, {"gen.glsl", "// 1\n// 2\n// 3\nfloat generated_value() { return 1.0 +; }\n"}}};
  try {
    engine::compile_compute(r);
    FAIL() << "expected ShaderCompileError";
  } catch (const engine::ShaderCompileError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("gen.glsl:4:"), std::string::npos) << what;
  }
}

TEST(ShaderCompiler, UndefinedMacroFailsAndDefinesMatter) {
  engine::CompileRequest r{"main.comp", {}, {{"main.comp", kMain}, {"gen.glsl", "float generated_value() { return 1.0; }\n"}}};
  EXPECT_THROW(engine::compile_compute(r), engine::ShaderCompileError);  // VALUE undefined
  r.defines = {{"VALUE", "3.0"}};
  EXPECT_NO_THROW(engine::compile_compute(r));
}

TEST(ShaderCompiler, SameInputIsCompiledOnce) {
  engine::CompileRequest r{"main.comp", {{"VALUE", "4.0"}},
                           {{"main.comp", kMain}, {"gen.glsl", "float generated_value() { return 5.0; }\n"}}};
  engine::CompileStats first, second;
  auto a = engine::compile_compute(r, &first);
  const auto entries = engine::shader_cache_size();
  auto b = engine::compile_compute(r, &second);
  EXPECT_FALSE(first.cache_hit);
  EXPECT_TRUE(second.cache_hit);
  EXPECT_EQ(a, b);
  EXPECT_EQ(engine::shader_cache_size(), entries);
  r.defines = {{"VALUE", "4.5"}};  // another define: another entry
  engine::compile_compute(r);
  EXPECT_EQ(engine::shader_cache_size(), entries + 1);
}

TEST(ShaderCompiler, EmbeddedLibraryShadersCompile) {
  EXPECT_NO_THROW(engine::compile_compute({"test_pattern.comp", {}, {}}));
  EXPECT_NO_THROW(engine::compile_compute({"tests/fill_3d.comp", {}, {}}));
}

}  // namespace
}  // namespace qtrace
