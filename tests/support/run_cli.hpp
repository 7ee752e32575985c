#pragma once
// Runs the qtrace executable of this build and captures its output.
#include <string>
#include <vector>

namespace qtrace::test {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// `env` entries are NAME=VALUE pairs set for this run only; `prefix` runs qtrace under another
// program (e.g. {"xvfb-run", "-a"}). Arguments are shell-quoted.
CliResult run_qtrace(const std::vector<std::string>& args, const std::vector<std::string>& env = {},
                     const std::vector<std::string>& prefix = {});

// Starts qtrace without waiting for it (stdin, stdout and stderr on /dev/null), with `env` entries
// added to this process's environment; returns its PID for kill() and waitpid().
int spawn_qtrace(const std::vector<std::string>& args, const std::vector<std::string>& env = {});

// A fresh empty folder under the system temp folder, for test outputs. It is removed when the test
// process ends, unless a test failed or QTRACE_KEEP_TEST_FILES is set.
std::string temp_dir(const std::string& tag);

// The bytes of a file (empty when it cannot be read).
std::string read_file(const std::string& path);

}  // namespace qtrace::test
