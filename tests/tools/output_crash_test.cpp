// `qtrace render` killed with SIGKILL while it writes: every output is its old file or a complete
// new one, nothing but the documented temporaries is left, and the next run removes those.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tools/image_io.hpp"
#include "run_cli.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;
using test::run_qtrace;

const std::string kScene = (fs::path(QTRACE_TEST_SOURCE_DIR) / "scenes" / "spheres.json").string();
const std::vector<std::string> kOutputs = {"c.png", "d.exr", "s.json"};
const std::regex kTemporary(R"(\.qtrace-tmp-[0-9]+-[0-9a-f]{16})");

std::vector<std::string> render_args(const fs::path& dir, const std::string& eye) {
  return {"render", kScene, "--size", "48x32", "--repeat", "1", "--eye", eye, "-o", (dir / "c.png").string(),
          "--depth", (dir / "d.exr").string(), "--stats", (dir / "s.json").string()};
}

// The entries of dir that are neither outputs nor documented temporaries, and the temporaries.
struct Leftovers {
  std::vector<std::string> unexpected, temporaries;
};
Leftovers leftovers(const fs::path& dir) {
  Leftovers l;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::find(kOutputs.begin(), kOutputs.end(), name) != kOutputs.end()) continue;
    (std::regex_match(name, kTemporary) && e.is_directory() ? l.temporaries : l.unexpected).push_back(name);
  }
  return l;
}

// A complete output: the images read back at the rendered size, the statistics parse.
void expect_complete(const fs::path& dir) {
  for (const char* image : {"c.png", "d.exr"}) {
    const io::FloatImage img = io::read_float_image(dir / image);
    EXPECT_EQ(img.width, 48) << image;
    EXPECT_EQ(img.height, 32) << image;
  }
  std::ifstream in(dir / "s.json");
  const auto stats = nlohmann::json::parse(in, nullptr, false);
  EXPECT_FALSE(stats.is_discarded());
  EXPECT_EQ(stats.value("method", ""), "sphere");
}

int kill_and_wait(int pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(OutputCrash, KilledBetweenStagingAndRenamingLeavesTheOldOutputs) {
  const fs::path dir = test::temp_dir("crash-staged");
  auto first = run_qtrace(render_args(dir, "3,2,4"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  std::vector<std::string> old;
  for (const std::string& o : kOutputs) old.push_back(test::read_file(dir / o));

  // Every output of the new render is staged, then qtrace sleeps before its first rename.
  const int pid = test::spawn_qtrace(render_args(dir, "-3,2,4"), {"QTRACE_TEST_PAUSE_BEFORE_COMMIT_MS=600000"});
  bool staged = false;
  for (int i = 0; i < 4800 && !staged; ++i) {  // up to 4 minutes on a slow machine
    for (const std::string& t : leftovers(dir).temporaries) {
      staged = staged || (fs::exists(dir / t / "c.png") && fs::exists(dir / t / "d.exr") && fs::exists(dir / t / "s.json"));
    }
    if (!staged) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const int status = kill_and_wait(pid);
  ASSERT_TRUE(staged) << "qtrace never staged its outputs";
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  for (std::size_t i = 0; i < kOutputs.size(); ++i) EXPECT_EQ(test::read_file(dir / kOutputs[i]), old[i]) << kOutputs[i];
  Leftovers l = leftovers(dir);
  EXPECT_TRUE(l.unexpected.empty()) << l.unexpected.front();
  EXPECT_EQ(l.temporaries.size(), 1u);  // the killed process's private folder, of the documented pattern

  // The next run removes it, and writes its own outputs.
  auto next = run_qtrace(render_args(dir, "-3,2,4"));
  ASSERT_EQ(next.exit_code, 0) << next.output;
  l = leftovers(dir);
  EXPECT_TRUE(l.unexpected.empty());
  EXPECT_TRUE(l.temporaries.empty());
  expect_complete(dir);
  EXPECT_NE(test::read_file(dir / "c.png"), old[0]);  // the new view
}

TEST(OutputCrash, KilledAtAnyMomentLeavesOldOrCompleteOutputs) {
  const fs::path dir = test::temp_dir("crash-any");
  auto first = run_qtrace(render_args(dir, "3,2,4"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  // Delays from start-up through rendering and writing (a run takes about half a second here;
  // wherever the kill lands, the property must hold).
  for (int delay_ms : {50, 150, 250, 350, 450, 550, 700, 900}) {
    SCOPED_TRACE(delay_ms);
    const int pid = test::spawn_qtrace(render_args(dir, delay_ms % 100 ? "-3,2,4" : "3,-2,4"));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill_and_wait(pid);
    expect_complete(dir);
    const Leftovers l = leftovers(dir);
    EXPECT_TRUE(l.unexpected.empty()) << l.unexpected.front();
    EXPECT_LE(l.temporaries.size(), 1u);
  }
  auto next = run_qtrace(render_args(dir, "3,2,4"));
  ASSERT_EQ(next.exit_code, 0) << next.output;
  const Leftovers l = leftovers(dir);
  EXPECT_TRUE(l.temporaries.empty());
  EXPECT_TRUE(l.unexpected.empty());
}

}  // namespace
}  // namespace qtrace
