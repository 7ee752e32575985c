#pragma once
// Runs the qtrace executable of this build and captures its output.
#include <string>
#include <vector>

namespace qtrace::test {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// `env` entries are NAME=VALUE pairs set for this run only. Arguments are shell-quoted.
CliResult run_qtrace(const std::vector<std::string>& args, const std::vector<std::string>& env = {});

// A fresh empty folder under the system temp folder, for test outputs.
std::string temp_dir(const std::string& tag);

}  // namespace qtrace::test
