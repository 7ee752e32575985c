// The node-kind table (scenegen/node_kinds.def) drives the reader, the emitter, the CPU reference
// and the docs: every kind must be readable, emitted, evaluated and documented.
#include <string>

#include <gtest/gtest.h>

#include "engine/error.hpp"
#include "scenegen/cpu_reference.hpp"
#include "scenegen/glsl_emitter.hpp"
#include "scenegen/scene.hpp"
#include "engine/shader_compiler.hpp"
#include "test_util.hpp"

namespace qtrace::scenegen_test {
namespace {

// A small valid node of each kind (operators and transforms around two spheres).
std::string sample(const scene::NodeKindInfo& k) {
  const std::string kids = R"("children": [{"type": "sphere", "r": 0.5}, {"type": "translate", "v": [0.6, 0, 0],
      "children": [{"type": "sphere", "r": 0.4, "color": [1, 0, 0]}]}])";
  const std::string type = "\"type\": \"" + std::string(k.keyword) + "\"";
  switch (k.kind) {
    case scene::NodeKind::sphere: return "{" + type + ", \"r\": 0.7}";
    case scene::NodeKind::box: return "{" + type + ", \"size\": [1, 0.6, 0.8]}";
    case scene::NodeKind::cylinder: return "{" + type + ", \"r\": 0.5, \"h\": 1, \"axis\": \"x\"}";
    case scene::NodeKind::cone: return "{" + type + ", \"r1\": 0.5, \"r2\": 0.1, \"h\": 1, \"axis\": \"y\"}";
    case scene::NodeKind::torus: return "{" + type + ", \"R\": 0.6, \"r\": 0.2}";
    case scene::NodeKind::plane:
      return R"({"type": "intersection", "children": [{"type": "sphere", "r": 1}, {"type": "plane", "normal": [1, 2, 3], "d": 0.1}]})";
    case scene::NodeKind::smooth_union:
    case scene::NodeKind::smooth_intersection:
    case scene::NodeKind::smooth_difference: return "{" + type + ", \"k\": 0.2, " + kids + "}";
    case scene::NodeKind::offset: return "{" + type + ", \"r\": 0.1, " + kids + "}";
    case scene::NodeKind::complement:
      return R"({"type": "difference", "children": [{"type": "sphere", "r": 1}, {"type": "complement", )" + kids + "}]}";
    case scene::NodeKind::translate: return "{" + type + ", \"v\": [1, 2, 3], " + kids + "}";
    case scene::NodeKind::rotate: return "{" + type + ", \"axis\": [1, 1, 0], \"deg\": 33, " + kids + "}";
    case scene::NodeKind::scale: return "{" + type + ", \"s\": [1, 2, 0.5], " + kids + "}";
    case scene::NodeKind::matrix:
      return "{" + type + ", \"m\": [[1, 0.2, 0, 1], [0, 1, 0, 0], [0.1, 0, 2, 0], [0, 0, 0, 1]], " + kids + "}";
    default: return "{" + type + ", " + kids + "}";
  }
}

TEST(scenegenKinds, EveryKindIsReadEmittedEvaluatedAndCompiled) {
  for (const scene::NodeKindInfo& k : scene::node_kinds()) {
    SCOPED_TRACE(std::string(k.keyword));
    EXPECT_EQ(scene::kind_from_keyword(k.keyword), k.kind);
    EXPECT_EQ(scene::keyword(k.kind), k.keyword);
    const scene::Scene s = scene::parse_json_scene(scene_text(sample(k)), "t.json");
    bool found = false;
    for (const scene::Node& n : s.nodes) found = found || n.kind == k.kind;
    EXPECT_TRUE(found);
    const std::string glsl = scene::emit_glsl(s);
    if (!k.glsl_file.empty()) {
      EXPECT_NE(glsl.find("#include \"" + std::string(k.glsl_file) + "\""), std::string::npos);
    }
    EXPECT_LT(scene::sdf(s, s.bounds.center() + 1e-3), 1e300);
    EXPECT_NO_THROW(engine::compile_compute({"tests/scene_compile.comp", {{"QTRACE_FLOAT64", "1"}}, {{"scene.glsl", glsl}}}));
  }
}

TEST(scenegenKinds, LibraryFilesAreTaggedExactOrBound) {
  for (const scene::NodeKindInfo& k : scene::node_kinds()) {
    if (k.glsl_file.empty()) continue;
    const std::string text = read_file(source_dir() / "glsl" / std::string(k.glsl_file));
    ASSERT_FALSE(text.empty()) << k.glsl_file;
    const bool exact = text.find("EXACT") != std::string::npos, bound = text.find("BOUND") != std::string::npos;
    EXPECT_TRUE(exact || bound) << k.glsl_file << " has no EXACT / BOUND tag";
    if (k.distance == scene::DistanceTag::Exact) {
      EXPECT_TRUE(exact) << k.glsl_file;
    }
    if (k.distance == scene::DistanceTag::Bound) {
      EXPECT_TRUE(bound) << k.glsl_file;
    }
  }
}

TEST(scenegenKinds, EveryKindIsDocumented) {
  const std::string doc = read_file(source_dir() / "docs/scene-format.md");
  ASSERT_FALSE(doc.empty());
  for (const scene::NodeKindInfo& k : scene::node_kinds()) {
    EXPECT_NE(doc.find("`" + std::string(k.keyword) + "`"), std::string::npos) << k.keyword << " is not in docs/scene-format.md";
  }
  for (const std::string limit : {"256", "32768", "131072", "65536", "up to 1024 are also inlined", "1e9", "64 MiB", "QTRACE_REGEN_GOLDEN"}) {
    EXPECT_NE(doc.find(limit), std::string::npos) << limit;
  }
}

}  // namespace
}  // namespace qtrace::scenegen_test
