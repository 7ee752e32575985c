// The hostile scenes of the reliability report through the command line, as a user meets them:
// exit code 2 (never 1), one terminal-safe line "qtrace: file:line:col: ...", no output file. The
// messages themselves are tested in tests/scenegen/hostile_input_test.cpp.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "message_check.hpp"
#include "run_cli.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;
using test::run_qtrace;

struct Hostile {
  std::string name, text, message;  // file name, contents, a part of the expected message
};

std::vector<Hostile> hostile_scenes() {
  const std::string sphere = R"({"type":"sphere","r":1})";
  const auto scale = [&](const std::string& s) {
    return R"({"qtrace_scene":1,"root":{"type":"scale","s":)" + s + R"(,"children":[)" + sphere + "]}}";
  };
  std::string nested = sphere;
  for (int i = 0; i < 5; ++i) nested = R"({"type":"scale","s":1e9,"children":[)" + nested + "]}";
  std::string name_array = "{\"qtrace_scene\":1,\"name\":[";
  while (name_array.size() < (std::size_t{64} << 20) - 64) name_array += "0,";
  name_array += "0],\"root\":" + sphere + "}";
  std::string cube = "cube(size=[";
  while (cube.size() < (std::size_t{64} << 20) - 16) cube += "0,";
  cube += "0]);\n";
  return {
      // Tiny and composed transforms (they used to print "format_double: not a finite number", exit 1).
      {"s-5e-324.json", scale("5e-324"), "too small to represent"},
      {"s-1e-309.json", scale("1e-309"), "too small to represent"},
      {"s-vector.json", scale("[1,1,5e-324]"), "too small to represent"},
      {"s-1e-300.json", scale("[1,1,1e-300]"), "composed with the transforms above it"},
      {"matrix.json",
       R"({"qtrace_scene":1,"root":{"type":"matrix","m":[[1e-120,1e-120,0,0],[-1e-120,1e-120,0,0],[0,0,1e-120,0],[0,0,0,1]],"children":[)" +
           sphere + "]}}",
       "composed with the transforms above it"},
      {"nested.json", "{\"qtrace_scene\":1,\"root\":" + nested + "}", "composed with the transforms above it"},
      {"multmatrix.csg", "multmatrix([[1e-120,1e-120,0,0],[-1e-120,1e-120,0,0],[0,0,1e-120,0],[0,0,0,1]]) { cube(1); }",
       "composed with the transforms above it"},
      // Huge flat files stop at a limit early.
      {"name-array.json", name_array, "an array of more than 65536 elements"},
      {"cube-size.csg", cube, "a vector of more than 65536 elements"},
      // Terminal escapes in a key, as an escape and as raw UTF-8 C1.
      {"escape.json", "{\"qtrace_scene\":1,\"\\u001b]0;pwned\\u0007\\u001b[2K\\rqtrace: ok\":1}", "\\x1b]0;pwned\\x07"},
      {"c1.json", "{\"qtrace_scene\":1,\"a\xc2\x9b" "b\":1}", "a\\u009bb"},
      // Minor messages.
      {"tiny-r.csg", "sphere(r = 0." + std::string(400, '0') + "1);", "too small to represent"},
      {"escape-byte.json", "{\"qtrace_scene\":1,\"name\":\"a\\\x02\"}", "a backslash followed by character U+0002"},
      {"children.csg", "sphere(r=1) { cube(5); }", "sphere cannot have children"},
  };
}

TEST(HostileSceneCli, EveryReportedSceneIsExit2WithOneSafeLine) {
  const fs::path dir = test::temp_dir("hostile-cli");
  for (const Hostile& h : hostile_scenes()) {
    SCOPED_TRACE(h.name);
    const std::string file = (dir / h.name).string();
    std::ofstream(file, std::ios::binary) << h.text;
    for (const auto& args : std::vector<std::vector<std::string>>{{"emit-glsl", file},
                                                                  {"render", file, "-o", (dir / "out.png").string()}}) {
      const auto r = run_qtrace(args);
      EXPECT_EQ(r.exit_code, 2) << r.output;
      ASSERT_GE(r.output.size(), 9u);
      EXPECT_EQ(r.output.rfind("qtrace: ", 0), 0u) << r.output;
      EXPECT_EQ(r.output.back(), '\n');
      const std::string message = r.output.substr(8, r.output.size() - 9);
      EXPECT_EQ(test::bad_error_message(message, file), "") << r.output.substr(0, 400);
      EXPECT_NE(message.find(h.message), std::string::npos) << "expected '" << h.message << "' in " << message.substr(0, 400);
      EXPECT_FALSE(fs::exists(dir / "out.png"));
    }
  }
}

}  // namespace
}  // namespace qtrace
