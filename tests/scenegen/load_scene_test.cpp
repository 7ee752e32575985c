// load_scene: dispatch by extension, unreadable files, and .scad through openscad.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "scenegen/cpu_reference.hpp"
#include "scenegen/scene.hpp"
#include "test_util.hpp"

namespace qtrace::scenegen_test {
namespace {

std::string load_error(const std::filesystem::path& p) {
  return input_error([&] { scene::load_scene(p); });
}

// Restores an environment variable when the test ends.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

bool openscad_installed() {
  for (const char* dir : {"/usr/bin", "/usr/local/bin"}) {
    if (std::filesystem::exists(std::filesystem::path(dir) / "openscad")) return true;
  }
  return false;
}

TEST(scenegenLoad, ByExtension) {
  const scene::Scene json = scene::load_scene(source_dir() / "scenes/paper/model0.json");
  EXPECT_EQ(json.name, "model0");
  EXPECT_EQ(json.source_file, (source_dir() / "scenes/paper/model0.json").string());
  const scene::Scene csg = scene::load_scene(source_dir() / "scenes/openscad/bracket.csg");
  EXPECT_EQ(csg.primitive_count, 11);
}

TEST(scenegenLoad, UnreadableFiles) {
  const auto missing = std::filesystem::temp_directory_path() / "qtrace-no-such-scene.json";
  EXPECT_TRUE(error_is(load_error(missing), missing.string() + ": cannot read: No such file or directory", {}));
  const auto dir = std::filesystem::temp_directory_path() / "qtrace-scene-dir.json";
  std::filesystem::create_directories(dir);
  EXPECT_TRUE(error_is(load_error(dir), dir.string() + ": cannot read: it is a directory", {}));
  std::filesystem::remove(dir);
  EXPECT_TRUE(error_is(load_error("scene.txt"), "scene.txt: unknown scene file extension \".txt\"",
                       {"expected .json, .csg or .scad"}));
  EXPECT_TRUE(error_is(load_error("scene"), "scene: unknown scene file extension (none)", {}));
}

TEST(scenegenLoad, ErrorsNameTheFile) {
  const auto path = std::filesystem::temp_directory_path() / "qtrace-bad-scene.json";
  std::ofstream(path) << "{\"qtrace_scene\": 1,\n  \"root\": {\"type\": \"sphere\", \"r\": -2}}\n";
  EXPECT_TRUE(error_is(load_error(path), path.string() + ":2:35:", {"\"r\" must be > 0 (got -2)", "(at /root/r)"}));
  std::filesystem::remove(path);
}

TEST(scenegenLoad, ScadWithoutOpenscad) {
  ScopedEnv path("PATH", "/nonexistent-qtrace-dir");
  const auto scad = source_dir() / "scenes/openscad/rounded.scad";
  EXPECT_TRUE(error_is(load_error(scad), scad.string() + ": cannot read an OpenSCAD .scad file: openscad is not installed",
                       {"openscad -o model.csg model.scad"}));
  EXPECT_TRUE(error_is(load_error("/nonexistent/x.scad"), "/nonexistent/x.scad: cannot read: No such file or directory", {}));
}

TEST(scenegenLoad, ScadThroughOpenscad) {
  ASSERT_TRUE(openscad_installed()) << "openscad is not installed (tools/install-deps.sh installs it)";
  const auto dir = source_dir() / "scenes/openscad";
  for (const char* name : {"primitives", "rounded"}) {
    const scene::Scene from_scad = scene::load_scene(dir / (std::string(name) + ".scad"));
    const scene::Scene from_csg = scene::load_scene(dir / (std::string(name) + ".csg"));
    EXPECT_EQ(from_scad.source_file, (dir / (std::string(name) + ".scad")).string());
    ASSERT_EQ(from_scad.nodes.size(), from_csg.nodes.size());
    for (const glm::dvec3& p : random_points(from_csg.bounds, 500, 3)) {
      ASSERT_EQ(scene::sdf(from_scad, p), scene::sdf(from_csg, p));
    }
  }
  // An OpenSCAD error is reported with openscad's own message; the temporary files are gone.
  const auto bad = std::filesystem::temp_directory_path() / "qtrace-bad.scad";
  std::ofstream(bad) << "cube(;\n";
  EXPECT_TRUE(error_is(load_error(bad), bad.string() + ": openscad failed", {}));
  std::filesystem::remove(bad);
  // A .scad whose output qtrace cannot read names the node, in openscad's .csg output.
  const auto hull = std::filesystem::temp_directory_path() / "qtrace-hull.scad";
  std::ofstream(hull) << "hull() { sphere(1); translate([2, 0, 0]) sphere(1); }\n";
  EXPECT_TRUE(error_is(load_error(hull), hull.string() + " (openscad .csg output):1:1:", {"unsupported OpenSCAD node \"hull\""}));
  std::filesystem::remove(hull);
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
    EXPECT_EQ(e.path().filename().string().rfind("qtrace-scad-" + std::to_string(::getpid()) + "-", 0), std::string::npos)
        << "left behind: " << e.path();
  }
}

}  // namespace
}  // namespace qtrace::scenegen_test
