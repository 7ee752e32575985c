// The generated scene.glsl: golden files for every shipped scene, "only what the scene uses",
// determinism, number formatting, and no scene-file strings in the output.
//
// Regenerate the golden files after an intended change to the generator:
//   QTRACE_REGEN_GOLDEN=1 ./scenegen_tests --gtest_filter='scenegenGlsl.Golden*'
// (or `QTRACE_REGEN_GOLDEN=1 ctest -R scenegenGlsl.Golden`), then review the diff.
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "scenegen/glsl_emitter.hpp"
#include "scenegen/scene.hpp"
#include "test_util.hpp"

namespace qtrace::scenegen_test {
namespace {

bool regen() {
  const char* v = std::getenv("QTRACE_REGEN_GOLDEN");
  return v && std::string(v) == "1";
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(scenegenGlsl, GoldenFiles) {
  const auto dir = source_dir() / "tests/scenegen/golden";
  const auto scenes = shipped_scenes();
  ASSERT_GE(scenes.size(), 9u + 6u + 4u * 2u);
  std::set<std::string> expected_files;
  for (const auto& path : scenes) {
    SCOPED_TRACE(path.string());
    const std::string glsl = scene::emit_glsl(scene::load_scene(path));
    const auto golden = dir / golden_name(path);
    expected_files.insert(golden.filename().string());
    if (regen()) {
      std::filesystem::create_directories(dir);
      std::ofstream(golden, std::ios::binary) << glsl;
      continue;
    }
    ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " is missing: run with QTRACE_REGEN_GOLDEN=1";
    const std::string want = read_file(golden);
    if (glsl != want) {
      // Point at the first differing line.
      std::size_t line = 1, i = 0;
      while (i < glsl.size() && i < want.size() && glsl[i] == want[i]) line += glsl[i++] == '\n';
      ADD_FAILURE() << golden << " differs from the generated GLSL at line " << line
                    << " (regenerate with QTRACE_REGEN_GOLDEN=1 if the change is intended)";
    }
  }
  // No stale golden files for scenes that no longer ship.
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_TRUE(expected_files.count(e.path().filename().string())) << "stale golden file " << e.path();
  }
}

TEST(scenegenGlsl, OnlyWhatTheSceneUses) {
  for (const char* file : {"scenes/spheres.json", "scenes/paper/model8.json"}) {
    SCOPED_TRACE(file);
    const std::string glsl = scene::emit_glsl(scene::load_scene(source_dir() / file));
    EXPECT_NE(glsl.find("#include \"sdf/sphere.glsl\""), std::string::npos);
    for (const char* absent : {"box", "cylinder", "cone", "torus", "plane", "smooth", "smin", "smax"}) {
      EXPECT_EQ(glsl.find(absent), std::string::npos) << absent;
    }
  }
  const std::string boxes = scene::emit_glsl(scene::load_scene(source_dir() / "scenes/paper/model1.json"));
  EXPECT_EQ(scene::glsl_library_files(scene::load_scene(source_dir() / "scenes/paper/model1.json")),
            std::vector<std::string>{"sdf/box.glsl"});
  EXPECT_EQ(count(boxes, "#include"), 1u);
  const scene::Scene smooth = scene::load_scene(source_dir() / "scenes/smooth.json");
  EXPECT_EQ(scene::glsl_library_files(smooth),
            (std::vector<std::string>{"sdf/box.glsl", "sdf/cylinder.glsl", "sdf/smooth.glsl", "sdf/sphere.glsl"}));
}

TEST(scenegenGlsl, OneLinePerNodeNamedAfterItsPath) {
  const scene::Scene s = scene::load_scene(source_dir() / "scenes/demo.json");
  const std::string glsl = scene::emit_glsl(s);
  const std::string sdf_part = glsl.substr(0, glsl.find("#if QT_SCENE_COLOR"));
  for (const scene::Node& n : s.nodes) {
    EXPECT_EQ(count(sdf_part, "real n" + n.id + " = "), 1u) << n.id;
    if (scene::is_transform(n.kind)) {
      EXPECT_EQ(count(sdf_part, "rvec3 p" + n.id + " = "), 1u) << n.id;
    }
  }
  EXPECT_NE(sdf_part.find("real n0_0_1 = sd_torus(p.xz, p.y, R(1.1lf), R(0.06lf));"), std::string::npos);
  EXPECT_NE(sdf_part.find("real n0_0 = max(n0_0_0, -n0_0_1);"), std::string::npos);
  EXPECT_NE(sdf_part.find("    return n0;\n"), std::string::npos);
  // Colours differ between parts: sdf_color selects them.
  EXPECT_NE(glsl.find("vec3 c0 = "), std::string::npos);
}

TEST(scenegenGlsl, Deterministic) {
  for (const auto& path : shipped_scenes()) {
    const std::string a = scene::emit_glsl(scene::load_scene(path));
    const std::string b = scene::emit_glsl(scene::load_scene(path));
    EXPECT_EQ(a, b) << path;
  }
  // Whitespace, names and descriptions do not change the output; the tree does.
  const std::string tree = R"({"type": "sphere", "r": 1})";
  const std::string a = scene::emit_glsl(scene::parse_json_scene(scene_text(tree), "a.json"));
  const std::string b = scene::emit_glsl(scene::parse_json_scene(
      "{\n  \"qtrace_scene\": 1, \"name\": \"other\",\n \"root\":   " + tree + "\n}\n", "b.json"));
  const std::string c = scene::emit_glsl(scene::parse_json_scene(scene_text(R"({"type": "sphere", "r": 2})"), "c.json"));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(scenegenGlsl, NoSceneStringsReachTheShader) {
  const std::string text = R"({"qtrace_scene": 1, "name": "EVIL_NAME_X */ #error", "description": "EVIL_DESC\n#define sdf",
      "root": {"type": "sphere", "r": 1}})";
  const scene::Scene s = scene::parse_json_scene(text, "EVIL_FILE.json");
  const std::string glsl = scene::emit_glsl(s);
  for (const char* evil : {"EVIL", "#error", "#define sdf"}) EXPECT_EQ(glsl.find(evil), std::string::npos) << evil;
}

TEST(scenegenGlsl, NumbersRoundTrip) {
  // The sphere is big enough for float32 at z = 1.2e8 (kMinFeatureSteps): numbers are 8 apart there.
  const scene::Scene s = scene::parse_json_scene(
      scene_text(R"({"type": "translate", "v": [0.30000000000000004, -1e-7, 123456789.125], "children": [
          {"type": "sphere", "r": 1e4}]})"),
      "t.json");
  const std::string glsl = scene::emit_glsl(s);
  EXPECT_NE(glsl.find("rvec3(R(0.30000000000000004lf), -R(1e-07lf), R(123456789.125lf))"), std::string::npos);
  EXPECT_EQ(scene::glsl_real(1.0), "R(1.0lf)");
  EXPECT_EQ(scene::glsl_real(-0.5), "-R(0.5lf)");
  EXPECT_EQ(scene::glsl_real(-0.0), "R(0.0lf)");
  EXPECT_EQ(scene::glsl_real(1e20), "R(1e+20lf)");
  // Every literal of every shipped scene is a floating constant and reads back as a double.
  const std::regex literal(R"(R\(([^)]*)lf\))");
  for (const auto& path : shipped_scenes()) {
    const std::string g = scene::emit_glsl(scene::load_scene(path));
    for (auto it = std::sregex_iterator(g.begin(), g.end(), literal); it != std::sregex_iterator(); ++it) {
      const std::string num = (*it)[1];
      ASSERT_NE(num.find_first_of(".e"), std::string::npos) << num;
      double v = 0;
      const auto [end, ec] = std::from_chars(num.data(), num.data() + num.size(), v);
      ASSERT_TRUE(ec == std::errc() && end == num.data() + num.size()) << num;
    }
    EXPECT_EQ(g.find("nan"), std::string::npos);
    EXPECT_EQ(g.find("inf"), std::string::npos);
  }
}

TEST(scenegenGlsl, LongFoldsAreSplit) {
  std::string children;
  for (int i = 0; i < 20; ++i) {
    children += std::string(i ? "," : "") + "{\"type\": \"translate\", \"v\": [" + std::to_string(i) +
                ", 0, 0], \"children\": [{\"type\": \"sphere\", \"r\": 0.4}]}";
  }
  const std::string glsl =
      scene::emit_glsl(scene::parse_json_scene(scene_text("{\"type\": \"union\", \"children\": [" + children + "]}"), "t.json"));
  EXPECT_NE(glsl.find("    real n0 = min(min(min(min(min(min(min(min(n0_0, n0_1)"), std::string::npos);
  EXPECT_NE(glsl.find("    n0 = min(min(min(min(min(min(min(min(n0, n0_9)"), std::string::npos);
  EXPECT_NE(glsl.find("    n0 = min(min(min(n0, n0_17), n0_18), n0_19);"), std::string::npos);
}

TEST(scenegenGlsl, Stats) {
  const scene::Scene s = scene::load_scene(source_dir() / "scenes/paper/model7.json");
  scene::EmitStats stats;
  const std::string glsl = scene::emit_glsl(s, &stats);
  EXPECT_EQ(stats.bytes, glsl.size());
  EXPECT_EQ(stats.primitives, 660);
  EXPECT_EQ(stats.operators, s.operator_count);
  // (stats.milliseconds is a measurement: reported by `qtrace emit-glsl --stats`, not asserted.)
}

}  // namespace
}  // namespace qtrace::scenegen_test
