// The float32 precision rule (scenegen/precision.cpp, docs/scene-format.md "Numbers and limits"): a
// primitive's smallest dimension in the scene's frame, counted in float32 steps at the largest
// coordinate of its box, must be at least kMinFeatureSteps (else an error at the primitive), and with
// the camera's eye counted too, at least kWarnFeatureSteps (else one warning). The cases sit on both
// sides of each threshold, so that an off-by-one in the rule or in the spacing fails here.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "message_check.hpp"
#include "test_util.hpp"

namespace qtrace {
namespace {
using scene::parse_json_scene;
using namespace scenegen_test;

// A sphere of radius r translated by v, with an optional camera; the sphere starts at line 3, column 3.
std::string far_sphere(const std::string& v, const std::string& r, const std::string& camera = "") {
  return "{\"qtrace_scene\": 1," + camera + "\n \"root\": {\"type\": \"translate\", \"v\": [" + v +
         "], \"children\": [\n  {\"type\": \"sphere\", \"r\": " + r + "}]}}";
}

TEST(scenegenPrecision, Float32Spacing) {
  EXPECT_EQ(scene::float32_spacing(1.0), std::ldexp(1.0, -23));
  EXPECT_EQ(scene::float32_spacing(1.999), std::ldexp(1.0, -23));
  EXPECT_EQ(scene::float32_spacing(2.0), std::ldexp(1.0, -22));
  EXPECT_EQ(scene::float32_spacing(1e9), 64.0);
  EXPECT_EQ(scene::float32_spacing(8388608.0), 1.0);  // 2^23: integers only
  EXPECT_EQ(scene::float32_spacing(0.0), std::ldexp(1.0, -149));
  // Agrees with the float type itself.
  for (double m : {3e-30, 0.1, 7.0, 1234.5, 3e7, 1e30}) {
    const float f = static_cast<float>(m);
    if (static_cast<double>(f) > m) continue;  // rounded up across a power of two
    EXPECT_EQ(scene::float32_spacing(m), double(std::nextafter(f, 1e38f)) - double(f)) << m;
  }
}

TEST(scenegenPrecision, AFeatureOfFewerThan16StepsIsRejectedAtThePrimitive) {
  // At x = 2^23 floats are 1 apart (the box reaches 2^23 + r): diameter 16 passes, 15 does not.
  EXPECT_NO_THROW(parse_json_scene(far_sphere("8388608, 0, 0", "8"), "t.json"));
  EXPECT_TRUE(error_is(json_error(far_sphere("8388608, 0, 0", "7.5")), "t.json:3:3:",
                       {"this sphere is 15 across", "at coordinates up to 8.39e+06", "float32 numbers are 1 apart",
                        "it spans 15 float32 steps", "at least 16 are needed", "(at /root/children/0)"}));
  // The issue's case: a unit sphere at 1e9, where floats are 64 apart.
  const std::string far = json_error(far_sphere("1e9, 0, 0", "1"));
  EXPECT_TRUE(error_is(far, "t.json:3:3:", {"64 apart", "0.0312 float32 steps"}));
  EXPECT_EQ(test::bad_error_message(far, "t.json"), "");
  // Composed transforms count: a scale of 1e-3 makes the sphere 2e-3 across; at x = 2000 floats are
  // 2^-13 apart (16.4 steps: accepted), at x = 5000 2^-11 (4.1 steps).
  const std::string scaled = R"({"qtrace_scene": 1, "root": {"type": "translate", "v": [X, 0, 0], "children": [
    {"type": "scale", "s": 1e-3, "children": [{"type": "sphere", "r": 1}]}]}})";
  auto at = [&](const std::string& x) { return std::string(scaled).replace(scaled.find('X'), 1, x); };
  EXPECT_NO_THROW(parse_json_scene(at("2000"), "t.json"));
  EXPECT_TRUE(error_is(json_error(at("5000")), "t.json:2:47:", {"this sphere is 0.002 across", "it spans 4.1 float32 steps",
                                                                "(at /root/children/0/children/0)"}));
  // Non-uniform: the smallest direction is what counts (a box 1 x 1 x 2e-6 at x = 4: 4.2 steps).
  EXPECT_TRUE(error_is(json_error(R"({"qtrace_scene": 1, "root": {"type": "translate", "v": [4, 0, 0], "children": [
    {"type": "scale", "s": [1, 1, 2e-6], "children": [{"type": "box", "size": [1, 1, 1]}]}]}})"),
                       "t.json:2:55:", {"this box is 2e-06 across", "4.19 float32 steps"}));
  // .csg files too, at the primitive.
  EXPECT_TRUE(error_is(csg_error("multmatrix([[1,0,0,1e8],[0,1,0,0],[0,0,1,0],[0,0,0,1]]) {\n  cube(size = [1, 1, 1]);\n}"),
                       "t.csg:2:3:", {"this box is 1 across", "8 apart"}));
}

TEST(scenegenPrecision, AFeatureOfFewerThan1024StepsGivesOneWarning) {
  // At 2^23: diameter 1024 gives no warning, 1023 one.
  EXPECT_TRUE(parse_json_scene(far_sphere("8388608, 0, 0", "512"), "t.json").warnings.empty());
  const scene::Scene s = parse_json_scene(far_sphere("8388608, 0, 0", "511.5"), "t.json");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(test::bad_error_message(s.warnings[0], "t.json"), "");
  EXPECT_TRUE(error_is(s.warnings[0], "t.json:3:3:", {"warning: this sphere is 1.02e+03 across", "it spans 1.02e+03 float32 steps (fewer than 1024)",
                                                     "renders lose precision", "move the scene towards the origin", "(at /root/children/0)"}));
  // One warning however many primitives are affected: the worst one is named (line 4).
  const scene::Scene two = parse_json_scene(R"({"qtrace_scene": 1, "root": {"type": "translate", "v": [1e5, 0, 0], "children": [
    {"type": "sphere", "r": 1},
    {"type": "box", "size": [0.5, 1, 1]}]}})", "t.json");
  ASSERT_EQ(two.warnings.size(), 1u);
  EXPECT_TRUE(error_is(two.warnings[0], "t.json:3:5:", {"this box is 0.5 across", "64 float32 steps"}));
  // Scenes near the origin, and every shipped scene, have none.
  EXPECT_TRUE(parse_json_scene(far_sphere("1000, 0, 0", "1"), "t.json").warnings.empty());
  for (const auto& path : shipped_scenes()) EXPECT_TRUE(scene::load_scene(path).warnings.empty()) << path;
}

TEST(scenegenPrecision, TheCameraEyeCountsForTheWarningOnly) {
  // A unit sphere at the origin seen from 1e6 away: rays carry errors of 0.0625 there. The geometry
  // is fine, so no error; the view is degraded, so a warning that names the eye.
  const scene::Scene s = parse_json_scene(far_sphere("0, 0, 0", "1", R"( "camera": {"eye": [0, 0, 1e6], "target": [0, 0, 0]},)"), "t.json");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(error_is(s.warnings[0], "t.json:3:3:", {"at coordinates up to 1e+06 (the camera's eye)", "32 float32 steps",
                                                     "move the scene and the camera towards the origin"}));
  // The default camera of a far scene is near the scene: the scene's own magnitude decides.
  EXPECT_TRUE(parse_json_scene(far_sphere("1000, 0, 0", "1"), "t.json").warnings.empty());
}

TEST(scenegenPrecision, PlanesAndLargeScenesAtTheOriginAreFine) {
  // A plane has no size of its own; the box it cuts does.
  EXPECT_TRUE(parse_json_scene(R"({"qtrace_scene": 1, "root": {"type": "intersection", "children": [
    {"type": "plane", "normal": [0, 1, 1], "d": 0.2}, {"type": "box", "size": [2, 2, 2]}]}})", "t.json").warnings.empty());
  // Large and small together: a 1e5-wide box and a unit sphere at the origin (default camera at about
  // 2.4e5, floats 0.0156 apart: 128 steps): a warning, not an error.
  const scene::Scene s = parse_json_scene(R"({"qtrace_scene": 1, "root": {"type": "union", "children": [
    {"type": "box", "size": [1e5, 10, 10]}, {"type": "sphere", "r": 1}]}})", "t.json");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(error_is(s.warnings[0], "t.json:2:45:", {"this sphere is 2 across", "(the camera's eye)"}));
}

}  // namespace
}  // namespace qtrace
