// Progress lines (tools/progress.hpp) appear on a terminal and never in a pipe: qtrace runs once
// under a pseudo-terminal (forkpty), where the field build's line must be drawn and erased, and with
// its output in a pipe (run_qtrace), where no line-redrawing byte may appear. --quiet silences it.
#include <cerrno>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include "run_cli.hpp"

namespace qtrace {
namespace {

const std::string kScene = std::string(QTRACE_TEST_SOURCE_DIR) + "/scenes/demo.json";
const std::vector<std::string> kField = {"field", kScene, "--field-res", "4", "--field-rays", "16", "--verify", "10"};
const std::vector<std::string> kRender = {"render", kScene, "--method", "sphere,enhanced", "--size", "32x24",
                                          "--repeat", "1"};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

struct TerminalRun {
  int exit_code = -1;
  std::string output;  // everything qtrace wrote to the terminal, stdout and stderr
};

// Runs qtrace with stdin, stdout and stderr on a new pseudo-terminal, 200 columns wide, and reads the
// terminal until qtrace exits.
TerminalRun run_on_terminal(const std::vector<std::string>& args) {
  winsize ws{};
  ws.ws_col = 200;
  ws.ws_row = 50;
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, &ws);
  if (pid < 0) return {};
  if (pid == 0) {
    std::vector<std::string> argv_s = {QTRACE_TEST_BINARY};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  TerminalRun r;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) {
      r.output.append(buf, std::size_t(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the child has exited and closed the terminal
    }
  }
  ::close(master);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// "\r" + text + erase to the end of the line: the redraw; "\r" + erase: the line taken away.
const std::string kErase = "\x1b[K";

TEST(Progress, FieldBuildShowsALineOnATerminal) {
  const auto r = run_on_terminal(kField);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "\rdemo | building the quadric field: ")) << r.output;
  EXPECT_TRUE(contains(r.output, "verifying the quadrics") || contains(r.output, "verify: ")) << r.output;
  EXPECT_TRUE(contains(r.output, "\r" + kErase)) << "the line is not erased: " << r.output;
  EXPECT_TRUE(contains(r.output, "quadric field 4x")) << r.output;
}

TEST(Progress, RenderShowsDoneAndTotalMethodsOnATerminal) {
  const auto r = run_on_terminal(kRender);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "\rdemo | sphere | 64 it | 0/2 methods | ")) << r.output;
  EXPECT_TRUE(contains(r.output, "\rdemo | enhanced | 64 it | 1/2 methods | ")) << r.output;
  // Each method's result line starts on a clean line: the progress line was erased first.
  EXPECT_TRUE(contains(r.output, "\r" + kErase + "enhanced: ")) << r.output;
}

TEST(Progress, QuietSilencesItOnATerminal) {
  for (const auto* base : {&kField, &kRender}) {
    auto args = *base;
    args.push_back("--quiet");
    const auto r = run_on_terminal(args);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(contains(r.output, kErase)) << r.output;
    EXPECT_FALSE(contains(r.output, "building the quadric field")) << r.output;
    EXPECT_FALSE(contains(r.output, " methods | ")) << r.output;
  }
}

TEST(Progress, NeverInAPipe) {
  for (const auto* args : {&kField, &kRender}) {
    const auto r = test::run_qtrace(*args);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(contains(r.output, "\r")) << r.output;
    EXPECT_FALSE(contains(r.output, kErase)) << r.output;
    EXPECT_FALSE(contains(r.output, "building the quadric field")) << r.output;
  }
}

}  // namespace
}  // namespace qtrace
