// tools/output_file: staged outputs are all-or-nothing, temporaries are private and exclusive (a
// planted symlink is never followed), and stale temporaries of a killed qtrace are removed by the
// documented rule only. No GPU.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "tools/output_file.hpp"
#include "run_cli.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Entries of dir whose name holds the temporary marker.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".qtrace-tmp-") != std::string::npos) out.push_back(name);
  }
  return out;
}

const std::regex kPattern(R"(\.qtrace-tmp-[0-9]+-[0-9a-f]{16})");

// Sets an environment variable for one test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

mode_t file_mode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::lstat(p.c_str(), &st), 0) << p;
  return st.st_mode;
}

TEST(OutputFile, StagedOutputsAreWrittenFirstAndRenamedTogether) {
  const fs::path a = test::temp_dir("staged-a"), b = test::temp_dir("staged-b");
  write(a / "one.txt", "old one");
  write(b / "three.txt", "old three");
  const mode_t old_umask = ::umask(022);
  {
    io::StagedOutputs out;
    io::write_text_file(out, a / "one.txt", "new one");
    io::write_text_file(out, a / "two.txt", "new two");
    io::write_text_file(out, b / "three.txt", "new three");
    // Staged, not committed: the outputs are as they were, the temporaries are private folders.
    EXPECT_EQ(test::read_file(a / "one.txt"), "old one");
    EXPECT_FALSE(fs::exists(a / "two.txt"));
    EXPECT_EQ(test::read_file(b / "three.txt"), "old three");
    for (const fs::path& dir : {a, b}) {
      const auto t = temporaries(dir);
      ASSERT_EQ(t.size(), 1u) << dir;
      EXPECT_TRUE(std::regex_match(t[0], kPattern)) << t[0];
      EXPECT_EQ(file_mode(dir / t[0]) & 0777, 0700u);
    }
    out.commit();
  }
  EXPECT_EQ(test::read_file(a / "one.txt"), "new one");
  EXPECT_EQ(test::read_file(a / "two.txt"), "new two");
  EXPECT_EQ(test::read_file(b / "three.txt"), "new three");
  EXPECT_TRUE(temporaries(a).empty());
  EXPECT_TRUE(temporaries(b).empty());
  EXPECT_EQ(file_mode(a / "two.txt") & 0777, 0644u);  // 0644 less the umask
  ::umask(077);
  io::write_text_file(a / "private.txt", "x");
  EXPECT_EQ(file_mode(a / "private.txt") & 0777, 0600u);
  ::umask(old_umask);
}

TEST(OutputFile, AFailedWriteLeavesEveryOutputAsItWas) {
  const fs::path dir = test::temp_dir("staged-fail");
  write(dir / "one.txt", "old one");
  EXPECT_THROW(
      {
        io::StagedOutputs out;
        io::write_text_file(out, dir / "one.txt", "new one");
        io::write_text_file(out, dir / "two.txt", "new two");
        out.stage(dir / "three.txt", [](const fs::path& temp) {
          write(temp, "half");
          throw io::OutputError("disk full (simulated)");
        });
        out.commit();
      },
      io::OutputError);
  EXPECT_EQ(test::read_file(dir / "one.txt"), "old one");
  EXPECT_FALSE(fs::exists(dir / "two.txt"));
  EXPECT_FALSE(fs::exists(dir / "three.txt"));
  EXPECT_TRUE(temporaries(dir).empty());
  // The same output twice in one set is refused.
  io::StagedOutputs twice;
  io::write_text_file(twice, dir / "x.txt", "1");
  EXPECT_THROW(io::write_text_file(twice, dir / "./x.txt", "2"), io::OutputError);
}

TEST(OutputFile, ACommitThatFailsMidwayRestoresTheOldFiles) {
  const fs::path a = test::temp_dir("commit-a"), b = test::temp_dir("commit-b");
  write(a / "one.txt", "old one");
  fs::create_directory_symlink(b, a / "link");
  {
    io::StagedOutputs out;
    io::write_text_file(out, a / "one.txt", "new one");
    io::write_text_file(out, a / "link" / "two.txt", "new two");
    // The second output's folder disappears after staging: its rename fails after the first succeeded.
    fs::remove(a / "link");
    fs::create_directory_symlink(a / "gone", a / "link");
    try {
      out.commit();
      ADD_FAILURE() << "commit succeeded";
    } catch (const io::OutputError& e) {
      EXPECT_NE(std::string(e.what()).find("no output was changed"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(test::read_file(a / "one.txt"), "old one");
  EXPECT_TRUE(temporaries(a).empty());
  fs::remove(a / "link");
  // A folder put where an output goes after staging: refused before any rename.
  {
    io::StagedOutputs out;
    io::write_text_file(out, a / "one.txt", "new one");
    io::write_text_file(out, a / "dir.txt", "new");
    fs::create_directory(a / "dir.txt");
    EXPECT_THROW(out.commit(), io::OutputError);
  }
  EXPECT_EQ(test::read_file(a / "one.txt"), "old one");
  EXPECT_TRUE(fs::is_directory(a / "dir.txt"));
  EXPECT_TRUE(temporaries(a).empty());
}

// The names QTRACE_TEST_TEMP_SEED=seed makes this process try, in order (output_file.hpp).
std::vector<std::string> predicted_names(unsigned long long seed, int n) {
  std::vector<std::string> out;
  for (int k = 0; k < n; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, ".qtrace-tmp-%ld-%016llx", static_cast<long>(::getpid()),
                  static_cast<unsigned long long>(std::mt19937_64(seed + k)()));
    out.push_back(name);
  }
  return out;
}

TEST(OutputFile, SymlinksPlantedAtEveryTemporaryNameAreNeverFollowed) {
  const fs::path dir = test::temp_dir("symlinks");
  const fs::path victims = test::temp_dir("symlink-victims");
  write(victims / "victim.txt", "precious");
  fs::create_directory(victims / "victim-dir");
  const ScopedEnv seed("QTRACE_TEST_TEMP_SEED", "12345");
  const std::vector<std::string> names = predicted_names(12345, 16);
  // Every name the temporary can take, but the last: links to a file and to a folder.
  for (std::size_t k = 0; k + 1 < names.size(); ++k) {
    fs::create_symlink(k % 2 ? victims / "victim.txt" : victims / "victim-dir", dir / names[k]);
  }
  io::write_text_file(dir / "out.txt", "output");
  EXPECT_EQ(test::read_file(dir / "out.txt"), "output");
  EXPECT_FALSE(fs::is_symlink(dir / "out.txt"));
  EXPECT_EQ(test::read_file(victims / "victim.txt"), "precious");
  EXPECT_TRUE(fs::is_empty(victims / "victim-dir"));
  // All of them taken: no output, and still nothing written through a link.
  fs::create_symlink(victims / "victim.txt", dir / names.back());
  try {
    io::write_text_file(dir / "out2.txt", "output");
    ADD_FAILURE() << "write succeeded";
  } catch (const io::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("16 random names were all taken"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out2.txt"));
  EXPECT_EQ(test::read_file(victims / "victim.txt"), "precious");
  EXPECT_TRUE(fs::is_empty(victims / "victim-dir"));
  // The planted links are not qtrace's: the stale-temporary rule leaves them alone too.
  io::check_output_path(dir / "out.txt");
  for (const std::string& n : names) EXPECT_TRUE(fs::is_symlink(dir / n)) << n;
}

TEST(OutputFile, TemporaryNamesAreRandom) {
  const fs::path dir = test::temp_dir("random-names");
  std::vector<std::string> seen;
  for (int i = 0; i < 2; ++i) {
    io::StagedOutputs out;
    io::write_text_file(out, dir / "x.txt", "x");
    const auto t = temporaries(dir);
    ASSERT_EQ(t.size(), 1u);
    EXPECT_TRUE(std::regex_match(t[0], kPattern)) << t[0];
    seen.push_back(t[0]);
  }
  EXPECT_NE(seen[0], seen[1]);
}

// A PID that no process has: a child that has exited and been reaped.
long dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(OutputFile, StaleTemporariesAreRemovedByTheDocumentedRuleOnly) {
  const fs::path dir = test::temp_dir("stale");
  const fs::path victims = test::temp_dir("stale-victims");
  write(victims / "victim.txt", "precious");
  const std::string hex = "0123456789abcdef";
  const auto make = [&](const std::string& name) {
    fs::create_directory(dir / name);
    write(dir / name / "out.exr", "partial");
    return dir / name;
  };
  const std::string me = std::to_string(::getpid());
  const fs::path dead = make(".qtrace-tmp-" + std::to_string(dead_pid()) + "-" + hex);  // removed
  const fs::path old = make(".qtrace-tmp-" + me + "-" + hex);                           // removed: > 1 hour
  const struct timespec two_hours_ago[2] = {{std::time(nullptr) - 7200, 0}, {std::time(nullptr) - 7200, 0}};
  ASSERT_EQ(::utimensat(AT_FDCWD, old.c_str(), two_hours_ago, 0), 0);
  const fs::path live = make(".qtrace-tmp-" + me + "-fedcba9876543210");               // kept: alive, recent
  const fs::path locked = make(".qtrace-tmp-" + std::to_string(dead_pid()) + "-ffffffffffffffff");  // kept: locked
  const int lock = ::open(locked.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_EQ(::flock(lock, LOCK_EX), 0);
  const fs::path near_miss1 = make(".qtrace-tmp-" + std::to_string(dead_pid()) + "-0123");        // kept: short hex
  const fs::path near_miss2 = make("x.qtrace-tmp-" + std::to_string(dead_pid()) + "-" + hex);     // kept: prefix
  const fs::path near_miss3 = make(".qtrace-tmp-" + std::to_string(dead_pid()) + "-" + hex + "0");  // kept: long
  const fs::path link = dir / (".qtrace-tmp-" + std::to_string(dead_pid()) + "-aaaaaaaaaaaaaaaa");  // kept: a link
  fs::create_symlink(victims, link);
  const fs::path file = dir / (".qtrace-tmp-" + std::to_string(dead_pid()) + "-bbbbbbbbbbbbbbbb");  // kept: a file
  write(file, "not a folder");

  io::check_output_path(dir / "out.exr");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(old));
  for (const fs::path& kept : {live, locked, near_miss1, near_miss2, near_miss3, file}) EXPECT_TRUE(fs::exists(kept)) << kept;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(test::read_file(victims / "victim.txt"), "precious");
  ::close(lock);
}

}  // namespace
}  // namespace qtrace
