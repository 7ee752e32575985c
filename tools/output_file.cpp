#include "output_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include <unistd.h>

namespace qtrace::io {
namespace fs = std::filesystem;

namespace {
fs::path temp_name(const fs::path& path) {
  fs::path dir = path.parent_path();
  std::string name = "." + path.stem().string() + ".qtrace-tmp-" + std::to_string(::getpid()) + path.extension().string();
  return dir.empty() ? fs::path(name) : dir / name;
}
}  // namespace

void check_output_path(const fs::path& path) {
  std::error_code ec;
  if (path.empty()) throw OutputError("output path is empty");
  if (fs::is_directory(path, ec)) throw OutputError(path.string() + ": is a directory");
  fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(dir, ec)) throw OutputError(path.string() + ": folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputError(path.string() + ": cannot write to folder " + dir.string() + " (" + std::strerror(errno) + ")");
}

void write_atomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  check_output_path(path);
  const fs::path temp = temp_name(path);
  try {
    write(temp);
    std::error_code ec;
    fs::rename(temp, path, ec);
    if (ec) throw OutputError(path.string() + ": cannot rename temporary file (" + ec.message() + ")");
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw;
  }
}

void write_text_file(const fs::path& path, const std::string& text) {
  write_atomically(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw OutputError(path.string() + ": write failed (" + std::strerror(errno) + ")");
  });
}

}  // namespace qtrace::io
