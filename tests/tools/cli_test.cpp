// The qtrace command line as a user sees it: help, version, the smoke render, and bad input
// (exit code 2, one clear message, no output file left behind).
#include <filesystem>

#include <gtest/gtest.h>

#include "tools/image_io.hpp"
#include "run_cli.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;
using test::run_qtrace;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// No file of the folder may be a leftover temporary.
void expect_no_temporaries(const std::string& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_FALSE(contains(entry.path().filename().string(), "qtrace-tmp")) << entry.path();
}

TEST(Cli, HelpAndVersion) {
  auto help = run_qtrace({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(contains(help.output, "smoke")) << help.output;
  EXPECT_TRUE(contains(help.output, "devices")) << help.output;
  auto version = run_qtrace({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_TRUE(contains(version.output, "qtrace 0.")) << version.output;
}

TEST(Cli, NoSubcommandOrUnknownOptionIsAUsageError) {
  EXPECT_EQ(run_qtrace({}).exit_code, 2);
  auto r = run_qtrace({"smoke", "--no-such-option"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.output, "--no-such-option")) << r.output;
}

TEST(Cli, SmokeRenderWritesPngAndExrWithTheTestPattern) {
  auto dir = test::temp_dir("smoke");
  auto r = run_qtrace({"smoke", "-o", dir + "/s.png", "--exr", dir + "/s.exr", "--size", "32x16"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "GPU")) << r.output;
  ASSERT_TRUE(fs::exists(dir + "/s.png"));
  auto exr = io::read_float_image(dir + "/s.exr");
  ASSERT_EQ(exr.width, 32);
  ASSERT_EQ(exr.height, 16);
  ASSERT_EQ(exr.channels.size(), 4u);
  // Texel (3, 2): u = 3.5 / 32, v = 2.5 / 16 (glsl/tests/pattern.glsl).
  const float* px = &exr.data[(2 * 32 + 3) * 4];
  EXPECT_EQ(px[0], 3.5f / 32.0f);
  EXPECT_EQ(px[1], 2.5f / 16.0f);
  expect_no_temporaries(dir);
}

TEST(Cli, NoVulkanDeviceIsExit2WithOneClearMessageAndNoFile) {
  auto dir = test::temp_dir("nodevice");
  auto r = run_qtrace({"smoke", "-o", dir + "/s.png"}, {"QTRACE_HIDE_DEVICES=1"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "no usable Vulkan device")) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/s.png"));
  expect_no_temporaries(dir);
}

TEST(Cli, UnwritableOutputIsExit2AndNamesThePath) {
  auto dir = test::temp_dir("unwritable");
  auto r = run_qtrace({"smoke", "-o", dir + "/missing/s.png"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, dir + "/missing/s.png")) << r.output;
  // A folder where the file should go.
  fs::create_directories(dir + "/taken.png");
  r = run_qtrace({"smoke", "-o", dir + "/taken.png"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "is a directory")) << r.output;
  // An EXR whose folder is missing fails before anything is written, so the PNG is not created either.
  r = run_qtrace({"smoke", "-o", dir + "/ok.png", "--exr", dir + "/nope/x.exr"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/ok.png"));
  expect_no_temporaries(dir);
}

TEST(Cli, BadSizeIsAUsageError) {
  for (const char* size : {"0x0", "10", "-5x5", "axb", "20000x10"}) {
    auto r = run_qtrace({"smoke", "--size", size});
    EXPECT_EQ(r.exit_code, 2) << size << ": " << r.output;
    EXPECT_TRUE(contains(r.output, "--size")) << r.output;
  }
}

}  // namespace
}  // namespace qtrace
