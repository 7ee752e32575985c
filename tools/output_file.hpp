#pragma once
// Output files are written to a temporary name beside the target and renamed into place, so a
// failure never leaves a half-written file behind.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace qtrace::io {

// An output could not be written. what() names the file and the reason. Exit code 2.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Fails early (before any GPU work) if `path` cannot be created: missing folder, no permission,
// or a folder in the way.
void check_output_path(const std::filesystem::path& path);

// Calls write(temp_path) and renames temp_path to `path`. The temporary keeps the extension of
// `path` (image writers choose the format by extension). On any failure the temporary is removed.
void write_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);

void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace qtrace::io
