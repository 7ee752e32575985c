// Ctrl-C (SIGINT) during long work: the command stops at its next check point, exits 130, and
// leaves no new file, no temporary, and the previous outputs untouched (tools/interrupt.hpp). A
// second SIGINT ends it at once.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "run_cli.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kScene = (fs::path(QTRACE_TEST_SOURCE_DIR) / "scenes" / "spheres.json").string();

// A field build of about half a minute on lavapipe (34x64x34 points, 8000 rays each), so that the
// signal arrives during it.
std::vector<std::string> long_field(std::vector<std::string> args) {
  for (const char* a : {"--field-res", "64", "--field-rays", "8000"}) args.emplace_back(a);
  if (args.front() != "field") args.insert(args.end(), {"--size", "32x24"});
  return args;
}

// Waits for pid up to `limit`; kills it and fails the test if it is still running then.
int wait_for(int pid, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ADD_FAILURE() << "still running " << limit.count() << " s after the signal";
      return -1;
    }
    std::this_thread::sleep_for(50ms);
  }
  return status;
}

bool still_running(int pid) {
  int status = 0;
  return ::waitpid(pid, &status, WNOHANG) == 0;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Interrupt, CtrlCDuringAFieldBuildExits130AndLeavesTheOldOutputs) {
  const fs::path dir = test::temp_dir("interrupt-render");
  {
    std::ofstream(dir / "c.png", std::ios::binary) << "the previous image";
  }
  const int pid = test::spawn_qtrace(long_field({"render", kScene, "--method", "quadric", "-o", (dir / "c.png").string(),
                                                 "--depth", (dir / "d.exr").string(), "--stats",
                                                 (dir / "s.json").string()}));
  std::this_thread::sleep_for(3s);
  ASSERT_TRUE(still_running(pid)) << "the render finished before the signal; the test needs a longer build";
  ::kill(pid, SIGINT);
  const int status = wait_for(pid, 60s);
  ASSERT_TRUE(WIFEXITED(status)) << "status " << status;
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(test::read_file(dir / "c.png"), "the previous image");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"c.png"});  // no new output, no temporary
}

TEST(Interrupt, CtrlCDuringBenchAndFieldWritesNothing) {
  for (const std::string command : {"bench", "field"}) {
    SCOPED_TRACE(command);
    const fs::path dir = test::temp_dir("interrupt-" + command);
    std::vector<std::string> args = {command, kScene};
    if (command == "bench") {
      for (const char* a : {"--methods", "quadric", "--iterations", "8", "--repeat", "1", "--json"}) args.emplace_back(a);
      args.push_back((dir / "rows.json").string());
    } else {
      args.insert(args.end(), {"-o", (dir / "field.exr").string(), "--slices", (dir / "slices").string()});
    }
    const int pid = test::spawn_qtrace(long_field(args));
    std::this_thread::sleep_for(3s);
    ASSERT_TRUE(still_running(pid));
    ::kill(pid, SIGINT);
    const int status = wait_for(pid, 60s);
    ASSERT_TRUE(WIFEXITED(status)) << "status " << status;
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_TRUE(entries(dir).empty()) << entries(dir).front();
  }
}

TEST(Interrupt, ASecondCtrlCEndsTheProcessAtOnce) {
  const fs::path dir = test::temp_dir("interrupt-twice");
  const int pid = test::spawn_qtrace(long_field({"render", kScene, "--method", "quadric", "-o", (dir / "c.png").string()}));
  std::this_thread::sleep_for(3s);
  ASSERT_TRUE(still_running(pid));
  ::kill(pid, SIGINT);
  ::kill(pid, SIGINT);
  const int status = wait_for(pid, 60s);
  // Either the first one was already handled (exit 130) or the second ended it (killed by SIGINT).
  EXPECT_TRUE((WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) || (WIFEXITED(status) && WEXITSTATUS(status) == 130))
      << "status " << status;
  EXPECT_FALSE(fs::exists(dir / "c.png"));
}

}  // namespace
}  // namespace qtrace
