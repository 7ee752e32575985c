// `qtrace render` as a user runs it: the --stats counts equal the sums over the --aov image, the
// outputs have the documented channels, and bad options or inputs give exit code 2, one clear
// message and no output file.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "render/camera.hpp"
#include "render/method.hpp"
#include "scenegen/scene.hpp"
#include "render_util.hpp"
#include "run_cli.hpp"
#include "tools/image_io.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;
using test::run_qtrace;

const std::string kScenes = (std::filesystem::path(QTRACE_TEST_SOURCE_DIR) / "scenes").string();
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

int channel(const io::FloatImage& img, const std::string& name) {
  for (std::size_t i = 0; i < img.channels.size(); ++i)
    if (img.channels[i] == name) return int(i);
  ADD_FAILURE() << "no channel " << name;
  return 0;
}

TEST(RenderCli, StatsCountsEqualTheSumsOverTheAovImage) {
  const auto dir = test::temp_dir("render-stats");
  for (const auto& info : render::methods()) {
    const std::string method(info.name);
    SCOPED_TRACE(method);
    auto r = run_qtrace({"render", kScenes + "/demo.json", "--method", method, "--size", "64x48", "--iterations", "24",
                         "--field-res", "8", "--field-rays", "64",
                         "--repeat", "2", "--stats", dir + "/s.json", "--aov", dir + "/a.exr", "--depth", dir + "/d.exr",
                         "--normal", dir + "/n.exr", "-o", dir + "/c.png", "--heatmap", dir + "/h.png"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(contains(r.output, std::string(method) + ": ")) << r.output;
    std::ifstream in(dir + "/s.json");
    auto stats = nlohmann::json::parse(in);
    auto aov = io::read_float_image(dir + "/a.exr");
    ASSERT_EQ(aov.width, 64);
    ASSERT_EQ(aov.height, 48);
    const int ci = channel(aov, "iterations"), ce = channel(aov, "evaluations"), cs = channel(aov, "status");
    const std::size_t nc = aov.channels.size();
    double it = 0, ev = 0, max_it = 0;
    std::uint64_t counts[3] = {}, in_bounds = 0;
    for (std::size_t i = 0; i < 64 * 48; ++i) {
      it += aov.data[i * nc + ci];
      ev += aov.data[i * nc + ce];
      max_it = std::max(max_it, double(aov.data[i * nc + ci]));
      in_bounds += aov.data[i * nc + ci] > 0 || aov.data[i * nc + ce] > 0 || aov.data[i * nc + cs] != 0;
      counts[int(aov.data[i * nc + cs])]++;
    }
    const auto& rays = stats["rays"];
    EXPECT_EQ(rays["total"].get<std::uint64_t>(), 64u * 48u);
    EXPECT_EQ(rays["misses"].get<std::uint64_t>(), counts[0]);
    EXPECT_EQ(rays["hits"].get<std::uint64_t>(), counts[1]);
    EXPECT_EQ(rays["unconverged"].get<std::uint64_t>(), counts[2]);
    EXPECT_DOUBLE_EQ(rays["mean_iterations"].get<double>(), it / (64 * 48));
    EXPECT_DOUBLE_EQ(rays["mean_sdf_evaluations"].get<double>(), ev / (64 * 48));
    EXPECT_DOUBLE_EQ(rays["max_iterations"].get<double>(), max_it);
    EXPECT_EQ(rays["in_bounds"].get<std::uint64_t>(), in_bounds);
    EXPECT_DOUBLE_EQ(rays["mean_sdf_evaluations_in_bounds"].get<double>(), ev / in_bounds);
    EXPECT_EQ(stats["method"], method);
    EXPECT_EQ(stats["iteration_limit"], 24);
    EXPECT_EQ(stats["gpu_ms"]["runs"].size(), 2u);
    EXPECT_GT(stats["gpu_ms"]["median"].get<double>(), 0.0);
    EXPECT_FALSE(stats["device"]["name"].get<std::string>().empty());
    EXPECT_FALSE(stats["device"]["host_cpu"].get<std::string>().empty());
    EXPECT_TRUE(stats["compile_ms"].contains("pipeline"));
    const bool quadric = render::uses_field(info.method);
    EXPECT_EQ(stats.contains("field"), quadric);
    if (quadric) {
      EXPECT_EQ(stats["field"]["rays_per_point"], 64);
      EXPECT_EQ(stats["field"]["resolution"][0].get<int>(), 8);  // demo.json's longest axes are x and z
      EXPECT_GT(stats["field"]["build_gpu_ms"].get<double>(), 0.0);
    }

    // Depth: Z, +inf exactly where the status is a miss.
    auto depth = io::read_float_image(dir + "/d.exr");
    ASSERT_EQ(depth.channels, std::vector<std::string>{"Z"});
    for (std::size_t i = 0; i < 64 * 48; ++i) {
      const bool miss = aov.data[i * nc + cs] == 0;
      EXPECT_EQ(std::isinf(depth.data[i]), miss) << i;
      if (!miss) {
        EXPECT_GT(depth.data[i], 0.0f);
      }
    }
    auto normal = io::read_float_image(dir + "/n.exr");
    EXPECT_EQ(normal.channels.size(), 3u);
    EXPECT_TRUE(fs::exists(dir + "/c.png"));
    EXPECT_TRUE(fs::exists(dir + "/h.png"));
  }
}

TEST(RenderCli, SeveralMethodsPrintATableAndSuffixOutputs) {
  const auto dir = test::temp_dir("render-all");
  auto r = run_qtrace({"render", kScenes + "/spheres.json", "--method", "all", "--size", "32x24", "--repeat", "1",
                       "--field-res", "6", "--field-rays", "32", "--stats", dir + "/s.json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "| method")) << r.output;
  EXPECT_TRUE(contains(r.output, "status != ref")) << r.output;
  for (const auto& info : render::methods()) {
    const std::string m(info.name);
    SCOPED_TRACE(m);
    std::ifstream in(dir + "/s-" + std::string(m) + ".json");
    ASSERT_TRUE(in.good());
    auto stats = nlohmann::json::parse(in);
    // The ground truth was rendered too, so every method is compared with it.
    ASSERT_TRUE(stats.contains("vs_reference"));
    EXPECT_LE(stats["vs_reference"]["depth_compared"].get<std::uint64_t>(),
              stats["rays"]["hits"].get<std::uint64_t>() + stats["rays"]["unconverged"].get<std::uint64_t>());
  }
}

// The ground truth as the command line writes it, against an independent truth: the closed-form
// intersections of the same spheres (tests/support/analytic.hpp), pixel by pixel.
TEST(RenderCli, ReferenceDepthMatchesTheClosedForm) {
  const auto dir = test::temp_dir("render-reference");
  using test::AnalyticPrimitive;
  const std::vector<AnalyticPrimitive> prims = {
      AnalyticPrimitive::sphere({0.0, 0.4, 0.0}, 0.5), AnalyticPrimitive::sphere({0.0, 1.1, 0.0}, 0.35),
      AnalyticPrimitive::sphere({0.0, 1.6, 0.0}, 0.25), AnalyticPrimitive::sphere({0.09, 1.68, 0.21}, 0.035),
      AnalyticPrimitive::sphere({-0.09, 1.68, 0.21}, 0.035), AnalyticPrimitive::sphere({0.0, 1.6, 0.25}, 0.05)};
  {
    std::ofstream out(dir + "/snowman.json");
    out << test::scene_json(prims);
  }
  constexpr int W = 64, H = 48;
  auto r = run_qtrace({"render", dir + "/snowman.json", "--method", "reference", "--size", "64x48", "--repeat", "1",
                       "--eye", "2.5,2,3.5", "--target", "0,0.9,0", "--fov", "45", "--depth", dir + "/z.exr"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto z = io::read_float_image(dir + "/z.exr");
  ASSERT_EQ(z.width, W);
  const int cz = channel(z, "Z");
  scene::Camera cam;
  cam.eye = {2.5, 2, 3.5};
  cam.target = {0, 0.9, 0};
  cam.fov_y_deg = 45;
  const auto basis = render::camera_basis(cam);
  const double size = test::bounds(prims).diagonal();
  int differ = 0, hits = 0;
  double worst = 0;
  for (int i = 0; i < W * H; ++i) {
    const double t = z.data[std::size_t(i) * z.channels.size() + std::size_t(cz)];
    const auto exact = test::intersect(prims, basis.eye, render::pixel_ray(basis, i % W, i / W, W, H));
    differ += exact.hit != std::isfinite(t);
    if (exact.hit && std::isfinite(t)) {
      ++hits;
      worst = std::max(worst, std::abs(t - exact.t) / size);
    }
  }
  EXPECT_GT(hits, 150);  // the snowman covers about 7 % of the image
  EXPECT_EQ(differ, 0);
  EXPECT_LE(worst, 1e-5);
}

TEST(RenderCli, BadOptionsAreExit2WithoutOutput) {
  const auto dir = test::temp_dir("render-bad");
  const std::string out = dir + "/x.png";
  const std::string scene = kScenes + "/spheres.json";
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Bad> cases = {
      {{"render", scene, "--method", "bogus", "-o", out}, "unknown method 'bogus'"},
      {{"render", scene, "--method", "quadric", "--field-res", "1", "-o", out}, "--field-res"},
      {{"render", scene, "--method", "quadric", "--field-unit", "inches", "-o", out}, "--field-unit"},
      {{"render", scene, "--size", "0x0", "-o", out}, "--size"},
      {{"render", scene, "--iterations", "0", "-o", out}, "--iterations"},
      {{"render", scene, "--prune-res", "0", "-o", out}, "--prune-res: 'auto' or a number in 1..256, got '0'"},
      {{"render", scene, "--prune-res", "257", "-o", out}, "--prune-res"},
      {{"render", scene, "--prune-res", "64x", "-o", out}, "--prune-res"},
      {{"render", scene, "--prune-res", "Auto", "-o", out}, "--prune-res"},
      {{"render", scene, "--prune-min", "-1", "-o", out}, "--prune-min: must be at least 0"},
      {{"render", scene, "--prune-field-min", "-1", "-o", out}, "--prune-field-min: must be at least 0"},
      {{"render", scene, "--fov", "180", "-o", out}, "fov"},
      {{"render", scene, "--eye", "0,0,0", "--target", "0,0,0", "-o", out}, "eye and target"},
      {{"render", scene, "--eye", "1,nan,2", "-o", out}, "--eye"},
      {{"render", dir + "/missing.json", "-o", out}, "missing.json"},
      {{"render", scene, "-o", dir + "/no/such/folder/x.png"}, "no/such/folder"},
      {{"render", scene, "-o", dir + "/x.jpg"}, ".png"},
      {{"render", scene, "-o", out, "--depth", dir + "/nope/d.exr"}, "nope/d.exr"},
  };
  for (const auto& c : cases) {
    auto r = run_qtrace(c.args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, c.message)) << "expected '" << c.message << "' in: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << r.output;
  }
  for (const auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
}

TEST(RenderCli, MalformedSceneNamesFileAndLine) {
  const auto dir = test::temp_dir("render-scene");
  {
    std::ofstream f(dir + "/bad.json");
    f << "{\n  \"qtrace_scene\": 1,\n  \"root\": {\"type\": \"sphere\", \"r\": -1}\n}\n";
  }
  auto r = run_qtrace({"render", dir + "/bad.json", "-o", dir + "/x.png"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "bad.json:3:")) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/x.png"));
  auto e = run_qtrace({"emit-glsl", dir + "/bad.json"});
  EXPECT_EQ(e.exit_code, 2) << e.output;
  EXPECT_TRUE(contains(e.output, "bad.json:3:")) << e.output;
}

// Every kind of bad scene input, through the command line: exit code 2, one line naming
// file:line:col (and the JSON path) or the reason, and no output file. The full message catalogue is
// tested at the library level in tests/scenegen.
TEST(RenderCli, BadSceneFilesAreExit2WithFileLineAndNoOutput) {
  const auto dir = test::temp_dir("render-badscene");
  const std::string head = "{\n \"qtrace_scene\": 1,\n";
  struct Bad {
    std::string name, text, message;
  };
  std::string deep = "{\"qtrace_scene\": 1, \"root\": ";
  for (int i = 0; i < 100000; ++i) deep += "{\"type\": \"union\", \"children\": [";
  deep += "{\"type\": \"sphere\", \"r\": 1}";
  for (int i = 0; i < 100000; ++i) deep += "]}";
  deep += "}";
  std::string many = head + " \"root\": {\"type\": \"union\", \"children\": [\n";
  for (int i = 0; i <= scene::kMaxPrimitives; ++i) many += std::string(i ? "," : "") + "{\"type\": \"sphere\", \"r\": 1}\n";
  many += "]}}\n";
  const std::vector<Bad> cases = {
      {"malformed.json", head + " \"root\": {\"type\": \"sphere\", \"r\": 1,}\n}\n", "malformed.json:3:"},
      {"nan.json", head + " \"root\": {\"type\": \"sphere\", \"r\": NaN}\n}\n", "nan.json:3:"},
      {"unknown.json", head + " \"root\": {\"type\": \"sphre\", \"r\": 1}\n}\n", "unknown.json:3:19: unknown node type"},
      {"missing.json", head + " \"root\": {\"type\": \"box\"}\n}\n", "missing.json:3:"},
      {"extra.json", head + " \"root\": {\"type\": \"sphere\", \"r\": 1, \"radius\": 2}\n}\n", "(at /root/radius)"},
      {"wrongtype.json", head + " \"root\": {\"type\": \"sphere\", \"r\": \"1\"}\n}\n", "wrongtype.json:3:34:"},
      {"inf.json", head + " \"root\": {\"type\": \"sphere\", \"r\": 1e999}\n}\n", "inf.json:3:34:"},
      {"negative.json", head + " \"root\": {\"type\": \"sphere\", \"r\": -0.5}\n}\n", "negative.json:3:"},
      {"zero.json", head + " \"root\": {\"type\": \"box\", \"size\": [1, 0, 1]}\n}\n", "(at /root/size/1)"},
      {"fov.json", head + " \"camera\": {\"eye\": [0,0,5], \"target\": [0,0,0], \"up\": [0,1,0], \"fov_y\": 180},\n \"root\": {\"type\": \"sphere\", \"r\": 1}\n}\n", "(at /camera/fov_y)"},
      {"empty.json", head + " \"root\": {\"type\": \"union\", \"children\": []}\n}\n", "empty.json:3:"},
      {"deep.json", deep, "deep.json:1:"},
      {"many.json", many, "many.json:"},
      {"poly.csg", "group() {\n\tpolyhedron(points = [[0, 0, 0], [1, 0, 0], [0, 1, 0]], faces = [[0, 1, 2]], convexity = 1);\n}\n", "poly.csg:2:2: unsupported OpenSCAD node \"polyhedron\""},
      {"malformed.csg", "group() {\n\tcube(size = [1, 1, 1], center = false)\n}\n", "malformed.csg:3:"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    { std::ofstream(dir + "/" + c.name) << c.text; }
    auto r = run_qtrace({"render", dir + "/" + c.name, "-o", dir + "/out.png"});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, c.message)) << "expected '" << c.message << "' in: " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
    EXPECT_FALSE(fs::exists(dir + "/out.png"));
  }
  // Not a readable file: a folder, a missing file.
  for (const std::string& path : {dir, dir + "/nothing-here.json"}) {
    auto r = run_qtrace({"render", path, "-o", dir + "/out.png"});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, path)) << r.output;
    EXPECT_FALSE(fs::exists(dir + "/out.png"));
  }
}

TEST(RenderCli, EmitGlslPrintsTheSceneAndItsCompileCost) {
  auto r = run_qtrace({"emit-glsl", kScenes + "/spheres.json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "sdf(")) << r.output;
  auto s = run_qtrace({"emit-glsl", "--stats", kScenes + "/paper/model1.json"});
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_TRUE(contains(s.output, "glslang")) << s.output;
  EXPECT_TRUE(contains(s.output, "pipeline creation")) << s.output;
}

}  // namespace
}  // namespace qtrace

namespace qtrace {
namespace {

TEST(BenchCli, RowsForEveryMethodAndLimitWithAccuracy) {
  const auto dir = test::temp_dir("bench");
  auto r = run_qtrace({"bench", kScenes + "/spheres.json", "--iterations", "4,32", "--size", "48x36", "--repeat", "2",
                       "--field-res", "8", "--field-rays", "64", "--csv", dir + "/b.csv", "--json", dir + "/b.json",
                       "--markdown", dir + "/b.md"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "| scene | prims | iterations | method |")) << r.output;
  std::ifstream in(dir + "/b.json");
  auto rows = nlohmann::json::parse(in);
  ASSERT_EQ(rows.size(), 10u);
  // Every row names the host's CPU, the last column of the CSV (on lavapipe it did the work).
  const std::string host = rows[0]["host_cpu"].get<std::string>();
  EXPECT_FALSE(host.empty());
  std::ifstream csv(dir + "/b.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1u + 2 * 5);  // header + 2 limits x 5 methods
  EXPECT_TRUE(lines[0].ends_with(",host_cpu")) << lines[0];
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_TRUE(lines[i].ends_with(",\"" + host + "\"")) << lines[i];
  EXPECT_TRUE(contains(r.output, "host " + host + ";")) << r.output;
  std::map<std::pair<int, std::string>, nlohmann::json> by;
  for (const auto& row : rows) by[{row["iterations"].get<int>(), row["method"].get<std::string>()}] = row;
  auto at = [&](int limit, const std::string& method) { return by[{limit, method}]; };
  for (int limit : {4, 32}) {
    EXPECT_DOUBLE_EQ(at(limit, "sphere")["vs_reference"]["depth_error_sum_vs_sphere"].get<double>(), 1.0);
    EXPECT_EQ(at(limit, "quadric-field")["mean_sdf_evaluations"].get<double>(), 0.0);
    EXPECT_GT(at(limit, "quadric")["field_build_ms"].get<double>(), 0.0);
  }
  // More iterations: fewer unconverged rays, and no larger error.
  for (const char* m : {"sphere", "relaxed", "enhanced", "quadric"}) {
    SCOPED_TRACE(m);
    EXPECT_LE(at(32, m)["unconverged"].get<int>(), at(4, m)["unconverged"].get<int>());
    EXPECT_LE(at(32, m)["vs_reference"]["mean_depth_error_rel_size"].get<double>(),
              at(4, m)["vs_reference"]["mean_depth_error_rel_size"].get<double>() * 1.0001);
  }
  EXPECT_GT(at(4, "sphere")["unconverged"].get<int>(), 0);  // 4 iterations cannot converge everywhere
}

// The timed frames of a group of rows go round the rows (docs/getting-started.md, "How the frames
// are timed"); the rows still come out in the order pruning mode, start, limit (as given), method,
// each with its own --repeat frames.
TEST(BenchCli, RowsKeepTheirOrderWhenTheirFramesAreInterleaved) {
  const auto dir = test::temp_dir("bench-order");
  auto r = run_qtrace({"bench", kScenes + "/spheres.json", "--methods", "relaxed,sphere", "--iterations", "8,4",
                       "--prune", "off,on", "--size", "32x24", "--repeat", "3", "--json", dir + "/b.json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir + "/b.json");
  const auto rows = nlohmann::json::parse(in);
  ASSERT_EQ(rows.size(), 8u);
  std::size_t i = 0;
  for (const char* prune : {"off", "on"})
    for (int limit : {8, 4})
      for (const char* method : {"relaxed", "sphere"}) {
        SCOPED_TRACE(i);
        const auto& row = rows[i++];
        EXPECT_EQ(row["prune"]["requested"].get<bool>(), std::string(prune) == "on");
        EXPECT_EQ(row["iterations"].get<int>(), limit);
        EXPECT_EQ(row["method"].get<std::string>(), method);
        EXPECT_EQ(row["gpu_ms"]["runs"].size(), 3u);
        EXPECT_EQ(row["start"].get<std::string>(), "box");
      }
}

TEST(BenchCli, ReportMeasuresBothStartsAndClassifiesEveryDifference) {
  const auto dir = test::temp_dir("bench-report");
  auto r = run_qtrace({"bench", kScenes + "/spheres.json", "--methods", "sphere,quadric", "--iterations", "8,32",
                       "--size", "48x36", "--repeat", "1", "--field-res", "8", "--field-rays", "64", "--start",
                       "box,camera", "--report", dir + "/report"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/report.md"));
  std::ifstream in(dir + "/report/results.json");
  auto rows = nlohmann::json::parse(in);
  ASSERT_EQ(rows.size(), 2u * 2u * 2u);  // starts x limits x methods
  std::map<std::tuple<std::string, int, std::string>, nlohmann::json> by;
  for (const auto& row : rows) {
    const auto& a = row["vs_reference"];
    // Every status difference is a false hit, a false miss or an unconverged ray, and each false
    // hit or miss is either explained by the pixel cone or not.
    EXPECT_EQ(a["false_hits"].get<int>(), a["false_hits_in_band"].get<int>() + a["false_hits_beyond"].get<int>());
    EXPECT_EQ(a["false_misses"].get<int>(),
              a["false_misses_in_band"].get<int>() + a["false_misses_beyond"].get<int>());
    EXPECT_LE(a["false_hits"].get<int>() + a["false_misses"].get<int>(), a["status_differs"].get<int>());
    EXPECT_LE(a["surface_error_px"]["median"].get<double>(), a["surface_error_px"]["p99"].get<double>());
    EXPECT_LE(a["surface_error_px"]["p99"].get<double>(), a["surface_error_px"]["max"].get<double>());
    by[{row["start"].get<std::string>(), row["iterations"].get<int>(), row["method"].get<std::string>()}] = row;
  }
  ASSERT_EQ(by.size(), rows.size());
  // Marching from the eye costs more steps than starting where the ray enters the scene's box:
  // every ray that misses the box is free in one and marched in the other.
  for (const char* m : {"sphere", "quadric"}) {
    SCOPED_TRACE(m);
    const auto iterations = [&](const char* start) {
      return by[std::make_tuple(std::string(start), 32, std::string(m))]["mean_iterations"].get<double>();
    };
    EXPECT_GT(iterations("camera"), iterations("box"));
  }
}

// --glsl-variant: every row once more with a folder's shader files in place of the built-in ones
// (a developer's tool for measuring a shader change frame by frame against the unchanged code). An
// empty folder replaces nothing, so its rows equal the built-in ones in every count; a folder whose
// sphere tracer takes half steps makes only the sphere-tracing rows spend more evaluations.
TEST(BenchCli, GlslVariantRowsUseTheFolderShaderFiles) {
  const auto dir = test::temp_dir("bench-variant");
  const std::string same = dir + "/same", half = dir + "/half";
  fs::create_directories(same);
  fs::create_directories(half + "/tracers");
  {
    std::ifstream in(std::string(QTRACE_TEST_SOURCE_DIR) + "/glsl/tracers/sphere.glsl");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string step = "t += r;";
    ASSERT_NE(text.find(step), std::string::npos);
    text.replace(text.find(step), step.size(), "t += 0.5 * r;");
    std::ofstream(half + "/tracers/sphere.glsl") << text;
  }
  for (const auto& [folder, halved] : {std::pair{same, false}, std::pair{half, true}}) {
    SCOPED_TRACE(folder);
    auto r = run_qtrace({"bench", kScenes + "/spheres.json", "--methods", "sphere,enhanced", "--iterations", "32",
                         "--size", "48x36", "--repeat", "2", "--glsl-variant", folder, "--csv", dir + "/b.csv",
                         "--json", dir + "/b.json"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "| sphere (variant) |")) << r.output;
    std::ifstream in(dir + "/b.json");
    const auto rows = nlohmann::json::parse(in);
    ASSERT_EQ(rows.size(), 4u);
    std::map<std::pair<std::string, std::string>, nlohmann::json> by;
    for (const auto& row : rows) by[{row["method"].get<std::string>(), row["glsl"].get<std::string>()}] = row;
    ASSERT_EQ(by.size(), 4u);
    for (const char* m : {"sphere", "enhanced"}) {
      SCOPED_TRACE(m);
      const auto& a = by[{m, "default"}];
      const auto& b = by[{m, "variant"}];
      const bool changed = halved && std::string(m) == "sphere";
      if (changed) {
        EXPECT_GT(b["mean_sdf_evaluations"].get<double>(), 1.2 * a["mean_sdf_evaluations"].get<double>());
      } else {
        EXPECT_EQ(b["mean_sdf_evaluations"], a["mean_sdf_evaluations"]);
        EXPECT_EQ(b["hits"], a["hits"]);
        EXPECT_EQ(b["vs_reference"]["mean_depth_error_rel_size"], a["vs_reference"]["mean_depth_error_rel_size"]);
      }
    }
    // The CSV has one more column, last: the shader files of the row.
    std::ifstream csv(dir + "/b.csv");
    std::vector<std::string> lines;
    for (std::string line; std::getline(csv, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 5u);
    EXPECT_TRUE(lines[0].ends_with(",host_cpu,glsl")) << lines[0];
    EXPECT_TRUE(lines[1].ends_with(",default")) << lines[1];
    EXPECT_TRUE(lines[4].ends_with(",variant")) << lines[4];
  }
}

TEST(BenchCli, BadOptionsAreExit2) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"bench", kScenes + "/spheres.json", "--methods", "reference"},
           {"bench", kScenes + "/spheres.json", "--iterations", "0"},
           {"bench", kScenes + "/spheres.json", "--iterations", "8,x"},
           {"bench", kScenes + "/missing.json"},
           {"bench", kScenes + "/spheres.json", "--glsl-variant", kScenes + "/no-such-folder"}}) {
    auto r = run_qtrace(args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
  }
}

}  // namespace
}  // namespace qtrace
