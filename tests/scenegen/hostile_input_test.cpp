// Hostile scene files found by a sanitizer build and a mutation fuzzer: transforms whose literals
// pass but whose composition does not, huge flat files that must stop at a limit early, keys that
// try to drive the terminal, and messages that used to mislead. Each gives one InputError with
// file:line:col, never another exception.
#include <string>

#include <gtest/gtest.h>

#include "message_check.hpp"
#include "scenegen/glsl_emitter.hpp"
#include "scenegen/scene.hpp"
#include "scenegen/scene_build.hpp"
#include "test_util.hpp"

namespace qtrace::scenegen_test {
namespace {

using scene::parse_csg_scene;
using scene::parse_json_scene;

// A scale node around a unit sphere, nested `levels` times.
std::string nested_scales(const std::string& s, int levels) {
  std::string node = R"({"type": "sphere", "r": 1})";
  for (int i = 0; i < levels; ++i) node = "{\"type\": \"scale\", \"s\": " + s + ", \"children\": [\n" + node + "]}";
  return scene_text(node);
}

// ---- Composed transforms --------------------------------------------------------------------------
TEST(scenegenHostile, SubnormalLiteralsAreRejectedWhereTheyAre) {
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "scale", "s": 5e-324, "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:52:", {"number \"5e-324\" is too small to represent", "(at /root/s)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "scale", "s": 1e-309, "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:52:", {"\"1e-309\" is too small"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "scale", "s": [1, 1, 5e-324], "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:59:", {"too small", "(at /root/s/2)"}));
}

TEST(scenegenHostile, ComposedScaleOutOfRangeIsRejectedAtTheNode) {
  // Each literal is fine; the map to the scene's frame is not.
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "scale", "s": [1, 1, 1e-300], "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:29:", {"this scale, composed with the transforms above it, scales by",
                                        "must lie within [1e-06, 1e+06]", "(at /root)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "matrix", "m": [[1e-120, 1e-120, 0, 0], [-1e-120, 1e-120, 0, 0],
      [0, 0, 1e-120, 0], [0, 0, 0, 1]], "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:29:", {"this matrix", "scales by 1e-120 to 1.41e-120", "(at /root)"}));
  // Five nested scales of 1e9: the outermost alone is already beyond 1e6.
  EXPECT_TRUE(error_is(json_error(nested_scales("1e9", 5)), "t.json:1:29:", {"scales by 1e+09 to 1e+09"}));
  // Nested scales of 100 compose to 1e6 after three levels; the fourth, innermost (line 4), is too much.
  EXPECT_NO_THROW(parse_json_scene(nested_scales("100", 3), "t.json"));
  EXPECT_TRUE(error_is(json_error(nested_scales("100", 4)), "t.json:4:1:",
                       {"this scale, composed with the transforms above it, scales by 1e+08 to 1e+08",
                        "(at /root/children/0/children/0/children/0)"}));
  EXPECT_TRUE(error_is(json_error(nested_scales("0.01", 4)), "t.json:4:1:", {"scales by 1e-08 to 1e-08"}));
  // A scale and its inverse cancel: the composed map is what counts.
  const scene::Scene back = parse_json_scene(scene_text(R"({"type": "scale", "s": 1e-4, "children": [
      {"type": "scale", "s": 1e4, "children": [{"type": "sphere", "r": 1}]}]})"),
                                             "t.json");
  EXPECT_NO_THROW(scene::emit_glsl(back));
  // The limits themselves are allowed.
  EXPECT_NO_THROW(scene::emit_glsl(parse_json_scene(nested_scales("1e6", 1), "t.json")));
  EXPECT_NO_THROW(scene::emit_glsl(parse_json_scene(nested_scales("1e-6", 1), "t.json")));
}

TEST(scenegenHostile, ComposedStretchIsLimited) {
  // Stretch 1e4 * 1e3 = 1e7 > 1e6, with every scale factor within range.
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "scale", "s": [1e4, 1, 1], "children": [
      {"type": "scale", "s": [1, 1, 1e-3], "children": [{"type": "sphere", "r": 1}]}]})")),
                       "t.json:2:7:", {"stretches one direction 1e+07 times more than another", "(at /root/children/0)"}));
  // Through a rotation: the stretch of the product, not of each factor.
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "scale", "s": [1e4, 1, 1], "children": [
      {"type": "rotate", "axis": [0, 0, 1], "deg": 90, "children": [
      {"type": "scale", "s": [1e-3, 1, 1], "children": [{"type": "sphere", "r": 1}]}]}]})")),
                       "t.json:3:7:", {"stretches one direction"}));
}

TEST(scenegenHostile, CsgMultmatrixComposition) {
  EXPECT_TRUE(error_is(csg_error("multmatrix([[1e-120,1e-120,0,0],[-1e-120,1e-120,0,0],[0,0,1e-120,0],[0,0,0,1]]) { cube(1); }"),
                       "t.csg:1:1:", {"this matrix, composed with the transforms above it", "(at /multmatrix)"}));
  std::string nested;
  for (int i = 0; i < 5; ++i) nested += "multmatrix([[1e3,0,0,0],[0,1e3,0,0],[0,0,1e3,0],[0,0,0,1]]) {\n";
  nested += "sphere(r = 1);\n";
  for (int i = 0; i < 5; ++i) nested += "}\n";
  EXPECT_TRUE(error_is(csg_error(nested), "t.csg:3:1:", {"this scale", "scales by 1e+09"}));
}

// ---- Bounded work ---------------------------------------------------------------------------------
TEST(scenegenHostile, HugeFlatJsonStopsAtTheArrayLimit) {
  // 64 MiB of "0," in a string-valued field: stopped at element 65537, not after building 32 M values.
  std::string text = "{\"qtrace_scene\":1,\"name\":[";
  while (text.size() < (std::size_t{64} << 20) - 64) text += "0,";
  text += "0],\"root\":{\"type\":\"sphere\",\"r\":1}}";
  ASSERT_LE(text.size(), scene::kMaxFileBytes);
  EXPECT_TRUE(error_is(json_error(text), "t.json:1:131099:",
                       {"an array of more than 65536 elements (the limit", "(at /name)"}));
}

TEST(scenegenHostile, HugeFlatJsonStopsAtTheValueLimit) {
  // Arrays under the length limit, but more values in all than the limit.
  std::string row = "[";
  for (int i = 0; i < 60000; ++i) row += i ? ",0" : "0";
  row += "]";
  std::string text = "{\"qtrace_scene\":1,\"name\":[";
  for (int i = 0; i < scene::kMaxValues / 60000 + 2; ++i) text += (i ? "," : "") + row;
  text += "],\"root\":{\"type\":\"sphere\",\"r\":1}}";
  EXPECT_TRUE(error_is(json_error(text), "t.json:1:",
                       {"more than " + std::to_string(scene::kMaxValues) + " JSON values in the file (the limit"}));
}

TEST(scenegenHostile, ValidSceneAtTheNodeLimitFitsTheValueLimit) {
  // Chains of 15 coloured matrices around a sphere, under one union, as many as the node limit
  // allows: 28 JSON values for each matrix node, the most a node takes.
  const int chains = (scene::kMaxNodes - 1) / 16;
  const std::string matrix = R"({"type":"matrix","m":[[0,1,0,0],[-1,0,0,0],[0,0,1,0],[0,0,0,1]],"color":[1,0,0],"children":[)";
  std::string text = "{\"qtrace_scene\":1,\"root\":{\"type\":\"union\",\"children\":[\n";
  for (int c = 0; c < chains; ++c) {
    text += c ? "," : "";
    for (int k = 0; k < 15; ++k) text += matrix;
    text += R"({"type":"sphere","r":1})";
    for (int k = 0; k < 15; ++k) text += "]}";
    text += "\n";
  }
  text += "]}}";
  const scene::Scene s = parse_json_scene(text, "t.json");
  EXPECT_EQ(s.nodes.size(), std::size_t(16 * chains + 1));
}

TEST(scenegenHostile, HugeFlatCsgStopsEarly) {
  std::string text = "cube(size=[";
  while (text.size() < (std::size_t{64} << 20) - 16) text += "0,";
  text += "0]);\n";
  EXPECT_TRUE(error_is(csg_error(text), "t.csg:1:131084:", {"a vector of more than 65536 elements (the limit"}));
  std::string statements;
  for (int i = 0; i <= scene::kMaxValues; ++i) statements += "group();";
  EXPECT_TRUE(error_is(csg_error(statements), "t.csg:1:",
                       {"more than " + std::to_string(scene::kMaxValues) + " statements and values in the file (the limit"}));
}

TEST(scenegenHostile, TextOverTheFileLimit) {
  const std::string text((std::size_t{64} << 20) + 1, ' ');
  EXPECT_TRUE(error_is(json_error(text), "t.json: the text is larger than 64 MiB (the limit)", {}));
  EXPECT_TRUE(error_is(csg_error(text), "t.csg: the text is larger than 64 MiB (the limit)", {}));
}

// ---- Messages are safe to print -------------------------------------------------------------------
// The message of a scene whose one top-level key is `key` (raw bytes of the file, inside quotes).
std::string unknown_key_error(const std::string& key) { return json_error("{\"qtrace_scene\":1,\"" + key + "\":1}"); }

TEST(scenegenHostile, KeysCannotDriveTheTerminal) {
  // The key of the report: sets the window title, erases the line and fakes a line of output.
  const std::string title = unknown_key_error("\\u001b]0;pwned\\u0007\\u001b[2K\\rqtrace: ok");
  EXPECT_TRUE(error_is(title, "t.json:1:19:", {"unknown field \"\\x1b]0;pwned\\x07\\x1b[2K\\x0dqtrace: ok\"",
                                              "(at /\\x1b]0;pwned\\x07\\x1b[2K\\x0dqtrace: ok)"}));
  EXPECT_EQ(test::bad_error_message(title, "t.json"), "");
  // C1 controls (CSI U+009B), written as an escape and as raw UTF-8: escaped in the message and the path.
  for (const std::string& key : {std::string("a\\u009bb"), std::string("a\xc2\x9b" "b")}) {
    const std::string m = unknown_key_error(key);
    EXPECT_TRUE(error_is(m, "t.json:1:19:", {"unknown field \"a\\u009bb\"", "(at /a\\u009bb)"})) << m;
    EXPECT_EQ(test::bad_error_message(m, "t.json"), "");
  }
  // DEL, bidirectional overrides, invalid UTF-8 (a stray continuation byte, an overlong '/', a
  // surrogate, a truncated sequence): escaped; valid letters are kept.
  struct Case {
    std::string key, shown;
  };
  for (const Case& c : {Case{"a\x7f" "b", "a\\x7fb"}, Case{"a\\u202eb", "a\\u202eb"}, Case{"\xe2\x80\xae", "\\u202e"},
                        Case{"a\x80" "b", "a\\x80b"}, Case{"\xc0\xaf", "\\xc0\\xaf"}, Case{"\xed\xa0\x80", "\\xed\\xa0\\x80"},
                        Case{"\xe2\x82", "\\xe2\\x82"}, Case{"\xff", "\\xff"}, Case{"caf\xc3\xa9", "caf\xc3\xa9"}}) {
    const std::string m = unknown_key_error(c.key);
    EXPECT_TRUE(error_is(m, "t.json:1:19:", {"unknown field \"" + c.shown + "\"", "(at /" + c.shown + ")"})) << m;
    EXPECT_EQ(test::bad_error_message(m, "t.json"), "") << m;
  }
}

TEST(scenegenHostile, EveryPartOfTheMessageIsEscaped) {
  // Strings in other messages, the file name, and a .csg identifier.
  const std::string type = json_error(scene_text("{\"type\": \"sph\\u009bere\\u001b[31m\"}"));
  EXPECT_TRUE(error_is(type, "t.json:1:38:", {"unknown node type \"sph\\u009bere\\x1b[31m\""})) << type;
  EXPECT_EQ(test::bad_error_message(type, "t.json"), "");
  const std::string file = input_error([] { parse_csg_scene("hull();", "evil\x1b]0;x\x07.csg"); });
  EXPECT_TRUE(error_is(file, "evil\\x1b]0;x\\x07.csg:1:1:", {"unsupported OpenSCAD node \"hull\""})) << file;
  const std::string csg = csg_error("sphere(r = 1, \xc2\x9b = 2);");
  EXPECT_TRUE(error_is(csg, "t.csg:1:15:", {"unexpected character U+009B"})) << csg;
  EXPECT_EQ(test::bad_error_message(csg, "t.csg"), "");
  // Long keys are cut in the message and in the path.
  const std::string long_key = unknown_key_error(std::string(100000, 'k'));
  EXPECT_LT(long_key.size(), 400u) << long_key;
}

TEST(scenegenHostile, PrintableEscapesOnlyWhatIsDangerous) {
  using scene::detail::printable;
  EXPECT_EQ(printable("plain text: 1.5 \"q\" \\ caf\xc3\xa9 \xe6\x97\xa5 \xf0\x9f\x98\x80"),
            "plain text: 1.5 \"q\" \\ caf\xc3\xa9 \xe6\x97\xa5 \xf0\x9f\x98\x80");
  EXPECT_EQ(printable(std::string("\x00\t\n\r\x1b\x7f", 6)), "\\x00\\x09\\x0a\\x0d\\x1b\\x7f");
  EXPECT_EQ(printable("\xc2\x80\xc2\x9f\xc2\xa0"), "\\u0080\\u009f\xc2\xa0");  // C1 escaped, NBSP kept
  EXPECT_EQ(printable("\xe2\x80\xa8\xe2\x81\xa6\xd8\x9c"), "\\u2028\\u2066\\u061c");
  EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // above U+10FFFF
  for (const std::string& s : {std::string("\x1b[2K\xc2\x9b\xff"), std::string("\xe2\x82"), std::string("ok")}) {
    EXPECT_EQ(printable(printable(s)), printable(s));
    EXPECT_EQ(test::unsafe_for_terminal(printable(s)), "");
  }
}

// ---- Messages that used to mislead ----------------------------------------------------------------
TEST(scenegenHostile, MinorMessages) {
  // A number below the double range is not "inf".
  const std::string zeros(400, '0');
  EXPECT_TRUE(error_is(csg_error("sphere(r = 0." + zeros + "1);"), "t.csg:1:12:",
                       {"is too small to represent", "write 0 if zero is meant"}));
  EXPECT_TRUE(error_is(csg_error("sphere(r = 1" + zeros + ");"), "t.csg:1:12:", {"is too large (it would be infinite)"}));
  EXPECT_TRUE(error_is(csg_error("sphere(r = 1e-400);"), "t.csg:1:12:", {"number \"1e-400\" is too small"}));
  EXPECT_TRUE(error_is(csg_error("sphere(r = 4e-320);"), "t.csg:1:12:", {"too small"}));
  // Small but normal: read as written.
  EXPECT_EQ(parse_csg_scene("multmatrix([[1,0,0,0.5e-300],[0,1,0,0],[0,0,1,0],[0,0,0,1]]) { sphere(r = 1); }", "t.csg")
                .root()
                .xf.forward_offset.x,
            0.5e-300);
  // As a size it is read too, and then rejected: float32 holds it as 0 (scenegen/precision.cpp).
  EXPECT_TRUE(error_is(csg_error("sphere(r = 0.5e-300);"), "t.csg:1:1:", {"this sphere is 1e-300 across", "at least 16 are needed"}));
  // Escapes and control characters in JSON strings.
  EXPECT_TRUE(error_is(json_error("{\"a\": \"\\q\"}"), "t.json:1:9:",
                       {"invalid escape \"\\q\" in a string (the escapes are \\\" \\\\ \\/ \\b \\f \\n \\r \\t and \\uXXXX)"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": \"\\\x02\"}"), "t.json:1:9:",
                       {"invalid escape in a string: a backslash followed by character U+0002"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": \"x\x02\"}"), "t.json:1:9:",
                       {"invalid character U+0002 in a string (control characters must be written as escapes, e.g. \\u0002)"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": \xff}"), "t.json:1:7:", {"unexpected byte 0xff (not UTF-8): expected a value"}));
  // A primitive with children: OpenSCAD warns and drops them; qtrace says so and stops.
  EXPECT_TRUE(error_is(csg_error("sphere(r=1) { cube(5); }"), "t.csg:1:15:",
                       {"sphere cannot have children", "\"cube\" here would be dropped", "(at /sphere/cube)"}));
  EXPECT_TRUE(error_is(csg_error("group() {\n  cube(1) {\n    sphere(2);\n  }\n}"), "t.csg:3:5:", {"cube cannot have children"}));
  EXPECT_TRUE(error_is(csg_error("cylinder(h=1, r=1) { %sphere(2); }"), "t.csg:1:23:", {"cylinder cannot have children"}));
  EXPECT_EQ(parse_csg_scene("sphere(r=1) { }", "t.csg").primitive_count, 1);  // an empty block has no children
}

}  // namespace
}  // namespace qtrace::scenegen_test
