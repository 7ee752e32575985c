// The JSON scene format: valid files, defaults, and every bad-input case of docs/scene-format.md,
// each checked for its message, file:line:col and JSON path.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "scenegen/cpu_reference.hpp"
#include "scenegen/scene.hpp"
#include "test_util.hpp"

namespace qtrace::scenegen_test {
namespace {

using scene::parse_json_scene;

// ---- Valid files -----------------------------------------------------------------------------------
TEST(scenegenJson, ReadsAllFieldsAndDefaults) {
  const scene::Scene s = parse_json_scene(R"({
  "qtrace_scene": 1, "name": "n\u00e9", "description": "d",
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0]},
  "root": {"type": "union", "color": [1, 0, 0], "children": [
    {"type": "cylinder", "r": 1, "h": 2},
    {"type": "translate", "v": [3, 0, 0], "children": [{"type": "sphere", "r": 0.5, "color": [0, 0, 1]}]}
  ]}
})",
                                          "t.json");
  EXPECT_EQ(s.name, "n\xc3\xa9");
  EXPECT_EQ(s.description, "d");
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->up, glm::dvec3(0, 1, 0));  // default up
  EXPECT_EQ(s.camera->fov_y_deg, 45.0);          // default fov_y
  ASSERT_EQ(s.nodes.size(), 4u);
  EXPECT_EQ(s.nodes[0].id, "0");
  EXPECT_EQ(s.nodes[1].id, "0_0");
  EXPECT_EQ(s.nodes[2].id, "0_1");
  EXPECT_EQ(s.nodes[3].id, "0_1_0");
  EXPECT_EQ(s.nodes[1].axis, scene::Axis::Z);  // default axis
  EXPECT_EQ(s.nodes[1].half_h, 1.0);
  EXPECT_EQ(s.nodes[1].effective_color, glm::dvec3(1, 0, 0));  // inherited
  EXPECT_EQ(s.nodes[3].effective_color, glm::dvec3(0, 0, 1));  // innermost wins
  EXPECT_EQ(s.nodes[3].loc.line, 6);
  EXPECT_EQ(s.nodes[3].where, "/root/children/1/children/0");
  EXPECT_EQ(s.primitive_count, 2);
  EXPECT_EQ(s.operator_count, 2);
  EXPECT_EQ(s.max_depth, 3);
  EXPECT_EQ(s.bounds.lo, glm::dvec3(-1, -1, -1));
  EXPECT_EQ(s.bounds.hi, glm::dvec3(3.5, 1, 1));
  EXPECT_FALSE(s.root().uniform_color);
}

TEST(scenegenJson, CameraOrDefault) {
  const scene::Scene s = parse_json_scene(scene_text(R"({"type": "box", "size": [2, 2, 2]})"), "t.json");
  EXPECT_FALSE(s.camera.has_value());
  const scene::Camera c = scene::camera_or_default(s);
  EXPECT_EQ(c.target, glm::dvec3(0.0));
  EXPECT_EQ(c.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(c.fov_y_deg, 45.0);
  // The bounding sphere (radius sqrt 3) fits the vertical field of view with a 10 % margin.
  EXPECT_NEAR(glm::length(c.eye - c.target), 1.1 * std::sqrt(3.0) / std::sin(22.5 * M_PI / 180.0), 1e-12);
  EXPECT_GT(c.eye.x, 0.0);
  EXPECT_GT(c.eye.y, 0.0);
  EXPECT_GT(c.eye.z, 0.0);
  // Every corner of the box is in front of the camera and inside the vertical field of view.
  const glm::dvec3 f = glm::normalize(c.target - c.eye);
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 q(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1);
    const glm::dvec3 d = q - c.eye;
    EXPECT_LT(std::acos(glm::dot(glm::normalize(d), f)), 22.5 * M_PI / 180.0);
  }
}

TEST(scenegenJson, IntegersStringsAndEscapes) {
  const scene::Scene s = parse_json_scene(
      "{\"qtrace_scene\":1,\"name\":\"a\\\"b\\\\c\\/d\\n\\t\\u0041\\ud83d\\ude00\",\"root\":{\"type\":\"sphere\",\"r\":2}}",
      "t.json");
  EXPECT_EQ(s.name, "a\"b\\c/d\n\tA\xf0\x9f\x98\x80");
  EXPECT_EQ(s.nodes[0].r, 2.0);
}

TEST(scenegenJson, PlaneNormalIsNormalized) {
  const scene::Scene s = parse_json_scene(
      scene_text(R"({"type": "intersection", "children": [{"type": "sphere", "r": 1},
                    {"type": "plane", "normal": [0, 2, 0], "d": 1}]})"),
      "t.json");
  EXPECT_EQ(s.nodes[2].normal, glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.nodes[2].d, 0.5);
  EXPECT_EQ(s.bounds.hi.y, 0.5);  // the axis-aligned half-space clips the box
}

// ---- Malformed JSON --------------------------------------------------------------------------------
TEST(scenegenJson, MalformedJson) {
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 1\n \"root\": {}}"), "t.json:2:2:",
                       {"expected ',' or '}' after an object member, found '\"'"}));
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 1, \"root\": {\"type\": \"sphere\", \"r\": 1,}}"), "t.json:1:55:",
                       {"trailing comma"}));
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 1, \"name\": \"abc}"), "t.json:1:29:", {"unterminated string"}));
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 1,\n\"name\": \"a\nb\"}"), "t.json:2:11:",
                       {"unterminated string", "\\n", "(at /name)"}));
  EXPECT_TRUE(error_is(json_error(""), "t.json:1:1:", {"empty"}));
  EXPECT_TRUE(error_is(json_error("  \n "), "t.json:2:2:", {"empty"}));
  EXPECT_TRUE(error_is(json_error("{} x"), "t.json:1:4:", {"after the end of the JSON document"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": tru}"), "t.json:1:7:", {"invalid literal \"tru\""}));
  EXPECT_TRUE(error_is(json_error("{\"a\": 01}"), "t.json:1:7:", {"leading zeros"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": 1.}"), "t.json:1:9:", {"expected a digit after '.'"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": [1, 2"), "t.json:1:12:", {"unexpected end of file", "(at /a)"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": {"), "t.json:1:8:", {"expected a key in double quotes", "end of file"}));
  EXPECT_TRUE(error_is(json_error("{a: 1}"), "t.json:1:2:", {"expected a key in double quotes, found 'a'"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": \"\\x\"}"), "t.json:1:9:", {"invalid escape"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": \"\\ud800\"}"), "t.json:1:14:", {"surrogate"}));
  EXPECT_TRUE(error_is(json_error("{\"a\" 1}"), "t.json:1:6:", {"expected ':'"}));
  EXPECT_TRUE(error_is(json_error("{\"a\": 1, \"a\": 2}"), "t.json:1:10:", {"duplicate key \"a\""}));
  EXPECT_TRUE(error_is(json_error("{\"a\": @}"), "t.json:1:7:", {"unexpected '@'"}));
  // Columns count characters, not bytes.
  EXPECT_TRUE(error_is(json_error("{\"\xc3\xa9\xc3\xa9\": @}"), "t.json:1:8:", {"unexpected '@'", "(at /\xc3\xa9\xc3\xa9)"}));
}

TEST(scenegenJson, TopLevel) {
  EXPECT_TRUE(error_is(json_error("[1]"), "t.json:1:1:", {"must be a JSON object, not an array"}));
  EXPECT_TRUE(error_is(json_error("{\"root\": {\"type\": \"sphere\", \"r\": 1}}"), "t.json:1:1:",
                       {"missing field \"qtrace_scene\""}));
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 2, \"root\": {}}"), "t.json:1:18:",
                       {"unsupported scene format version 2", "(at /qtrace_scene)"}));
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": \"1\"}"), "t.json:1:18:", {"must be a number, not a string"}));
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 1}"), "t.json:1:1:", {"missing field \"root\""}));
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 1, \"roots\": {}}"), "t.json:1:21:",
                       {"unknown field \"roots\" in a scene file", "did you mean \"root\"?", "(at /roots)"}));
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 1, \"name\": 5, \"root\": {}}"), "t.json:1:29:",
                       {"\"name\" must be a string, not a number", "(at /name)"}));
}

// ---- Node errors -----------------------------------------------------------------------------------
TEST(scenegenJson, UnknownType) {
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 1,\n \"root\": {\"type\": \"torrus\", \"R\": 1, \"r\": 0.2}}"),
                       "t.json:2:19:", {"unknown node type \"torrus\"", "did you mean \"torus\"?", "(at /root/type)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "blobby"})")), "t.json:1:38:",
                       {"unknown node type \"blobby\"", "known types: sphere, box"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"r": 1})")), "t.json:1:29:", {"a node needs a \"type\"", "(at /root)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": 3})")), "t.json:1:38:", {"\"type\" must be a string"}));
  EXPECT_TRUE(error_is(json_error(scene_text("[]")), "t.json:1:29:", {"a node must be an object, not an array"}));
}

TEST(scenegenJson, MissingAndExtraFields) {
  const std::string missing = "{\"qtrace_scene\": 1, \"root\": {\"type\": \"union\", \"children\": [\n"
                              "  {\"type\": \"box\"}]}}";
  EXPECT_TRUE(error_is(json_error(missing), "t.json:2:3:",
                       {"missing field \"size\" (a box needs: size)", "(at /root/children/0)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "cone", "r1": 1, "h": 1})")), "t.json:1:29:",
                       {"missing field \"r2\" (a cone needs: r1, r2, h)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "union"})")), "t.json:1:29:", {"missing field \"children\""}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "radius": 1})")), "t.json:1:48:",
                       {"unknown field \"radius\" in a sphere (allowed: type, color, r)", "(at /root/radius)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": 1, "children": []})")), "t.json:1:56:",
                       {"unknown field \"children\" in a sphere"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "box", "sise": [1, 1, 1]})")), "t.json:1:45:",
                       {"did you mean \"size\"?"}));
  EXPECT_TRUE(error_is(json_error("{\"qtrace_scene\": 1, \"camera\": {\"eye\": [0, 0, 1], \"target\": [0, 0, 0], "
                                  "\"fov\": 40}, \"root\": {\"type\": \"sphere\", \"r\": 1}}"),
                       "t.json:1:71:", {"unknown field \"fov\" in the camera", "(at /camera/fov)"}));
}

TEST(scenegenJson, WrongTypes) {
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": "1"})")), "t.json:1:53:",
                       {"\"r\" must be a number, not a string", "(at /root/r)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "box", "size": 1})")), "t.json:1:53:",
                       {"\"size\" must be an array of 3 numbers, not a number", "(at /root/size)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "box", "size": [1, 2]})")), "t.json:1:53:",
                       {"\"size\" must be an array of 3 numbers, not an array of 2"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "box", "size": [1, null, 2]})")), "t.json:1:57:",
                       {"\"size[1]\" must be a number, not null", "(at /root/size/1)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "union", "children": {}})")), "t.json:1:59:",
                       {"\"children\" must be an array of nodes, not an object"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "cylinder", "r": 1, "h": 1, "axis": "w"})")), "t.json:1:74:",
                       {"\"axis\" must be \"x\", \"y\" or \"z\", not \"w\"", "(at /root/axis)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": 1, "color": [1, 0.5, 2]})")), "t.json:1:74:",
                       {"\"color[2]\" must lie in [0, 1] (got 2)", "(at /root/color/2)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "scale", "s": true, "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:52:", {"\"s\" must be a number or an array of 3 numbers, not a boolean"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "matrix", "m": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]],
      "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:53:", {"\"m\" must be an array of 4 rows, not an array of 3"}));
}

TEST(scenegenJson, NonFiniteNumbers) {
  // JSON has no NaN or Infinity literals; a huge exponent would overflow to infinity.
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": NaN})")), "t.json:1:53:",
                       {"NaN, Infinity", "finite", "(at /root/r)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": Infinity})")), "t.json:1:53:", {"finite"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": -Infinity})")), "t.json:1:53:",
                       {"-Infinity is not JSON"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": 1e999})")), "t.json:1:53:",
                       {"number \"1e999\" is too large (it would be infinite)", "(at /root/r)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": -12.5e400})")), "t.json:1:53:", {"too large"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": 1e10})")), "t.json:1:53:",
                       {"out of range", "1e+09"}));
  // A tiny number is not silently read as 0 (or as a subnormal that lost its digits).
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": 1e-999})")), "t.json:1:53:",
                       {"number \"1e-999\" is too small to represent", "(at /root/r)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": 4e-320})")), "t.json:1:53:", {"too small"}));
  EXPECT_NO_THROW(parse_json_scene(scene_text(R"({"type": "sphere", "r": 1, "color": [0e-999, 0.0e5, 0]})"), "t.json"));
}

TEST(scenegenJson, NegativeOrZeroSizes) {
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": 0})")), "t.json:1:53:",
                       {"\"r\" must be > 0 (got 0)", "(at /root/r)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "sphere", "r": -1})")), "t.json:1:53:", {"must be > 0 (got -1)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "box", "size": [1, 0, 1]})")), "t.json:1:57:",
                       {"\"size[1]\" must be > 0 (got 0)", "(at /root/size/1)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "cylinder", "r": 1, "h": -2})")), "t.json:1:63:",
                       {"\"h\" must be > 0 (got -2)", "(at /root/h)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "cone", "r1": 0, "r2": 0, "h": 1})")), "t.json:1:61:",
                       {"\"r1\" and \"r2\" cannot both be 0"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "cone", "r1": -1, "r2": 1, "h": 1})")), "t.json:1:52:",
                       {"\"r1\" must be >= 0 (got -1)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "torus", "R": 1, "r": 0})")), "t.json:1:60:", {"\"r\" must be > 0"}));
  EXPECT_TRUE(error_is(json_error(scene_text(
                           R"({"type": "smooth_union", "k": 0, "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:59:", {"\"k\" must be > 0 (got 0)", "(at /root/k)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "scale", "s": 0, "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:52:", {"\"s\" must be > 0 (got 0); use a matrix to mirror"}));
  EXPECT_TRUE(error_is(json_error(scene_text(
                           R"({"type": "scale", "s": [1, -1, 1], "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:56:", {"\"s[1]\" must be > 0 (got -1)", "(at /root/s/1)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "plane", "normal": [0, 0, 0], "d": 1})")), "t.json:1:57:",
                       {"\"normal\" must not be the zero vector"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "rotate", "axis": [0, 0, 0], "deg": 1,
                       "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:56:", {"\"axis\" must not be the zero vector"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "matrix", "m": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]],
      "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:53:", {"singular", "(at /root/m)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "matrix", "m": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]],
      "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:96:", {"the last row of \"m\" must be [0, 0, 0, 1]", "(at /root/m/3)"}));
}

TEST(scenegenJson, Camera) {
  auto with_camera = [](const std::string& camera) {
    return "{\"qtrace_scene\": 1, \"camera\": " + camera + ", \"root\": {\"type\": \"sphere\", \"r\": 1}}";
  };
  for (const char* fov : {"0", "180", "-5", "200"}) {
    EXPECT_TRUE(error_is(json_error(with_camera(std::string(R"({"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y": )") +
                                                fov + "}")),
                         "t.json:1:80:", {"\"fov_y\" must lie strictly between 0 and 180 degrees", "(at /camera/fov_y)"}))
        << fov;
  }
  EXPECT_NO_THROW(parse_json_scene(with_camera(R"({"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y": 179.9})"), "t.json"));
  EXPECT_TRUE(error_is(json_error(with_camera(R"({"eye": [1, 2, 3], "target": [1, 2, 3]})")), "t.json:1:31:",
                       {"\"eye\" and \"target\" are the same point", "(at /camera)"}));
  EXPECT_TRUE(error_is(json_error(with_camera(R"({"eye": [0, 5, 0], "target": [0, 0, 0]})")), "t.json:1:31:",
                       {"\"up\" is parallel to the viewing direction"}));
  EXPECT_TRUE(error_is(json_error(with_camera(R"({"target": [0, 0, 0]})")), "t.json:1:31:", {"missing field \"eye\""}));
  EXPECT_TRUE(error_is(json_error(with_camera("7")), "t.json:1:31:", {"\"camera\" must be an object"}));
}

TEST(scenegenJson, EmptyTree) {
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "union", "children": []})")), "t.json:1:59:",
                       {"\"children\" is empty: a union needs at least one child", "(at /root/children)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "offset", "r": 1, "children": []})")), "t.json:1:68:",
                       {"an offset needs at least one child"}));
  EXPECT_TRUE(error_is(json_error(scene_text("{}")), "t.json:1:29:", {"a node needs a \"type\""}));
}

TEST(scenegenJson, UnboundedScene) {
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "plane", "normal": [0, 1, 0], "d": 0})")), "t.json:1:29:",
                       {"the scene is unbounded", "(at /root)"}));
  EXPECT_TRUE(error_is(json_error(scene_text(R"({"type": "complement", "children": [{"type": "sphere", "r": 1}]})")),
                       "t.json:1:29:", {"unbounded"}));
  // Bounded once intersected or subtracted from.
  EXPECT_NO_THROW(parse_json_scene(scene_text(R"({"type": "difference", "children": [{"type": "sphere", "r": 1},
      {"type": "plane", "normal": [1, 1, 1], "d": 0}]})"),
                                   "t.json"));
}

// A chain of n unions around a sphere, one node per line.
std::string deep_unions(int n) {
  std::string text = "{\"qtrace_scene\": 1, \"root\":\n";
  for (int i = 0; i < n; ++i) text += "{\"type\": \"union\", \"children\": [\n";
  text += "{\"type\": \"sphere\", \"r\": 1}";
  for (int i = 0; i < n; ++i) text += "]}";
  return text + "}";
}

TEST(scenegenJson, NestingLimit) {
  EXPECT_NO_THROW(parse_json_scene(deep_unions(scene::kMaxDepth - 1), "t.json"));  // depth 256 with the sphere
  // Node 257 (on line 258) is one too deep.
  EXPECT_TRUE(error_is(json_error(deep_unions(scene::kMaxDepth)), "t.json:258:1:",
                       {"nodes nested deeper than 256 levels (the limit)", "(at /root/children/0/.../children/0/children/0/children/0)"}));
  // 100 000 levels: the JSON reader stops at its own limit before recursing further (no stack overflow).
  EXPECT_TRUE(error_is(json_error(deep_unions(100000)), "t.json:261:31:",
                       {"nested deeper than 520 levels", "at most 256 nodes deep"}));
  EXPECT_TRUE(error_is(json_error(std::string(100000, '[')), "t.json:1:521:", {"nested deeper than 520 levels"}));
  EXPECT_TRUE(error_is(json_error("{\"a\":" + std::string(100000, '[')), "t.json:1:525:", {"nested deeper"}));
}

TEST(scenegenJson, PrimitiveLimit) {
  auto spheres = [](int n) {
    std::string text = "{\"qtrace_scene\": 1, \"root\": {\"type\": \"union\", \"children\": [\n";
    for (int i = 0; i < n; ++i) text += std::string(i ? "," : "") + "{\"type\": \"sphere\", \"r\": 1}\n";
    return text + "]}}";
  };
  const scene::Scene ok = parse_json_scene(spheres(scene::kMaxPrimitives), "t.json");
  EXPECT_EQ(ok.primitive_count, scene::kMaxPrimitives);
  // Sphere kMaxPrimitives + 1, on line kMaxPrimitives + 2, is over the limit.
  const int n = scene::kMaxPrimitives;
  EXPECT_TRUE(error_is(json_error(spheres(n + 1)), "t.json:" + std::to_string(n + 2) + ":2:",
                       {"more than " + std::to_string(n) + " primitives (the limit)",
                        "(at /root/children/" + std::to_string(n) + ")"}));
}

TEST(scenegenJson, NodeLimit) {
  // Spheres under the primitive limit, each under 15 offsets: groups of 16 nodes, one per line after
  // the first. Node kMaxNodes + 1 lies in group (kMaxNodes - 1) / 16 (0-based; node 1 is the root).
  const int groups = scene::kMaxNodes / 16 + 2;
  ASSERT_LT(groups, scene::kMaxPrimitives);
  std::string text = "{\"qtrace_scene\": 1, \"root\": {\"type\": \"union\", \"children\": [\n";
  for (int i = 0; i < groups; ++i) {
    text += i ? "," : "";
    for (int k = 0; k < 15; ++k) text += "{\"type\": \"offset\", \"r\": 0, \"children\": [";
    text += "{\"type\": \"sphere\", \"r\": 1}";
    for (int k = 0; k < 15; ++k) text += "]}";
    text += "\n";
  }
  text += "]}}";
  const int group = (scene::kMaxNodes - 1) / 16;  // node 1 is the root
  EXPECT_TRUE(error_is(json_error(text), "t.json:" + std::to_string(group + 2) + ":",
                       {"more than " + std::to_string(scene::kMaxNodes) + " nodes (the limit)",
                        "(at /root/children/" + std::to_string(group) + "/"}));
}

TEST(scenegenJson, MessagesNeverSpanLines) {
  // A key with a line break still gives a one-line message.
  EXPECT_TRUE(error_is(json_error(scene_text("{\"type\": \"sphere\", \"r\": 1, \"a\\nb\": 1}")), "t.json:1:56:",
                       {"unknown field \"a\\x0ab\""}));
}

}  // namespace
}  // namespace qtrace::scenegen_test
