// `qtrace view` in a real window under Xvfb: the frames it presents come from the same render pass
// as `qtrace render`, so its screenshot must equal the rendered PNG byte for byte. Without a display
// it fails with exit code 2 and says why.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "run_cli.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;
using test::run_qtrace;

const std::string kScene = (fs::path(QTRACE_TEST_SOURCE_DIR) / "scenes" / "demo.json").string();

TEST(View, ScreenshotUnderXvfbEqualsTheRenderedImage) {
  ASSERT_EQ(std::system("command -v xvfb-run >/dev/null 2>&1"), 0) << "xvfb-run is not installed (tools/install-deps.sh installs xvfb)";
  const auto dir = test::temp_dir("view");
  auto v = run_qtrace({"view", kScene, "--method", "enhanced", "--size", "96x72", "--frames", "3", "--screenshot",
                       dir + "/view.png"},
                      {}, {"xvfb-run", "-a", "-s", "-screen 0 640x480x24"});
  ASSERT_EQ(v.exit_code, 0) << v.output;
  auto r = run_qtrace({"render", kScene, "--method", "enhanced", "--size", "96x72", "-o", dir + "/render.png"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto a = test::read_file(dir + "/view.png"), b = test::read_file(dir + "/render.png");
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the window's last frame differs from qtrace render's image";
}

TEST(View, NoDisplayIsExit2WithAReason) {
  auto v = run_qtrace({"view", kScene, "--frames", "1"}, {"DISPLAY=", "WAYLAND_DISPLAY="});
  EXPECT_EQ(v.exit_code, 2) << v.output;
  EXPECT_NE(v.output.find("display"), std::string::npos) << v.output;
}

}  // namespace
}  // namespace qtrace
