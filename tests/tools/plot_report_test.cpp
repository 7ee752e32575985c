// tools/plot-report.py on a synthetic results.json (two scenes, two methods, three iteration limits,
// in the bench's row format): it writes every plot as SVG and PNG and a report.md that links them,
// orders the curves by the rows' method_index (by name in older files),
// the same bytes on a second run, and it fails with a clear message on a missing or malformed file.
// matplotlib is a test dependency (tools/install-deps.sh): without it these tests fail, they are not skipped.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "run_cli.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;

const std::string kScript = std::string(QTRACE_TEST_SOURCE_DIR) + "/tools/plot-report.py";

struct Run {
  int exit_code = -1;
  std::string output;
};

Run run_script(const std::string& dir) {
  const std::string cmd = "/usr/bin/python3 '" + kScript + "' '" + dir + "' 2>&1";
  Run r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool have_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0; }

// A row as `qtrace bench` writes it; the newer keys only where `new_keys`.
nlohmann::json row(const std::string& scene, const std::string& method, int limit, double ms, bool new_keys) {
  const double error = (method == "sphere" ? 2.0 : 1.0) / limit;
  nlohmann::json vs = {{"status_differs", 40 / limit},
                       {"mean_depth_error_rel_size", error / 100},
                       {"max_depth_error_rel_size", error},
                       {"depth_error_sum_vs_sphere", method == "sphere" ? 1.0 : 0.5}};
  nlohmann::json r = {{"scene", scene},
                      {"primitives", 14},
                      {"iterations", limit},
                      {"method", method},
                      {"gpu_ms", {{"median", ms}, {"min", ms * 0.9}, {"max", ms * 1.1}, {"runs", {ms}}}},
                      {"mean_sdf_evaluations", 0.5 * limit},
                      {"mean_sdf_evaluations_in_bounds", 0.8 * limit},
                      {"mean_iterations_in_bounds", 0.6 * limit},
                      {"mean_iterations", 0.375 * limit},
                      {"hits", 3000},
                      {"misses", 1800},
                      {"unconverged", 480 / limit},
                      {"width", 80},
                      {"height", 60},
                      {"device", "llvmpipe (LLVM 15.0.6, 256 bits)"},
                      {"driver", "llvmpipe: Mesa 22.3.6"},
                      {"field_build_ms", 0},
                      {"prune", {{"requested", true}, {"eval", "inline"}, {"mean_active_primitives", 14}, {"build_ms", 0}}},
                      {"vs_reference", vs}};
  if (new_keys) {
    r["start"] = "box";
    r["method_index"] = method == "sphere" ? 0 : 4;  // their places in render/methods.def
    r["ground_truth"] = false;
    r["vs_reference"]["false_hits_in_band"] = 5;
    r["vs_reference"]["false_hits_beyond"] = 0;
    r["vs_reference"]["false_misses_in_band"] = 2;
    r["vs_reference"]["false_misses_beyond"] = 1;
    r["vs_reference"]["surface_error_px"] = {{"median", error}, {"p99", 4 * error}, {"max", 10 * error}, {"pixels", 2900}};
    r["vs_reference"]["unconverged_shortfall_rel_size"] = {{"mean", 0.01}, {"max", 0.1}};
  }
  return r;
}

void write_results(const std::string& dir, bool new_keys) {
  nlohmann::json rows = nlohmann::json::array();
  for (const char* scene : {"scenes/paper/model0.json", "scenes/paper/model7.json"})
    for (const char* method : {"sphere", "quadric"})
      for (int limit : {8, 16, 32}) rows.push_back(row(scene, method, limit, limit * (method[0] == 's' ? 1.0 : 0.7), new_keys));
  std::ofstream(dir + "/results.json") << rows.dump(1);
}

TEST(PlotReport, WritesEveryPlotAndAReportThatLinksThem) {
  ASSERT_TRUE(have_matplotlib()) << "/usr/bin/python3 cannot import matplotlib (tools/install-deps.sh installs python3-matplotlib)";
  for (const bool new_keys : {true, false}) {
    SCOPED_TRACE(new_keys ? "with the newer keys" : "an older results.json");
    const auto dir = test::temp_dir(new_keys ? "plot-new" : "plot-old");
    write_results(dir, new_keys);
    const auto r = run_script(dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string report = test::read_file(dir + "/report.md");
    EXPECT_NE(report.find("llvmpipe (LLVM 15.0.6, 256 bits)"), std::string::npos) << report;
    std::vector<std::string> plots = {"summary"};
    for (const char* scene : {"model0", "model7"})
      for (const char* kind : {"pareto", "unconverged", "evaluations"}) plots.push_back(std::string(scene) + "-" + kind);
    for (const auto& p : plots) {
      for (const char* ext : {".svg", ".png"}) EXPECT_GT(fs::file_size(dir + "/" + p + ext), 1000u) << p << ext;
      EXPECT_NE(report.find("](" + p + ".svg)"), std::string::npos) << "report.md does not embed " << p;
    }
    // One table row per bench row: 2 scenes x 2 methods x 3 limits.
    std::size_t rows = 0;
    for (std::size_t at = 0; (at = report.find("\n| sphere | ", at)) != std::string::npos; ++at) ++rows;
    for (std::size_t at = 0; (at = report.find("\n| quadric | ", at)) != std::string::npos; ++at) ++rows;
    EXPECT_EQ(rows, 12u) << report;
    // Curves and rows follow the method table where the rows say their place in it (sphere first),
    // else the methods' names (quadric first).
    EXPECT_EQ(report.find("\n| sphere | ") < report.find("\n| quadric | "), new_keys) << report;
    // Deterministic: a second run writes the same bytes.
    const std::string svg = test::read_file(dir + "/model7-pareto.svg"), png = test::read_file(dir + "/summary.png");
    ASSERT_EQ(run_script(dir).exit_code, 0);
    EXPECT_EQ(test::read_file(dir + "/model7-pareto.svg"), svg);
    EXPECT_EQ(test::read_file(dir + "/summary.png"), png);
    EXPECT_EQ(test::read_file(dir + "/report.md"), report);
  }
}

TEST(PlotReport, MissingOrMalformedResultsAreAClearFailure) {
  ASSERT_TRUE(have_matplotlib()) << "/usr/bin/python3 cannot import matplotlib (tools/install-deps.sh installs python3-matplotlib)";
  const auto dir = test::temp_dir("plot-bad");
  auto r = run_script(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("results.json: missing"), std::string::npos) << r.output;
  struct Bad {
    std::string text, message;
  };
  const Bad cases[] = {
      {"[{\"scene\": ", "not valid JSON"},
      {"{}", "expected a JSON array"},
      {"[]", "holds no rows"},
      {"[{\"scene\": \"a.json\", \"method\": \"sphere\", \"iterations\": 8}]", "gpu_ms.median"},
      {"[{\"scene\": \"a.json\", \"method\": \"sphere\", \"iterations\": \"8\", \"gpu_ms\": {\"median\": 1}}]", "'iterations'"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir + "/results.json") << c.text;
    r = run_script(dir);
    EXPECT_NE(r.exit_code, 0) << c.text;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.text << " -> " << r.output;
    EXPECT_FALSE(fs::exists(dir + "/report.md"));
  }
}

}  // namespace
}  // namespace qtrace
