#include "output_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <string_view>
#include <system_error>
#include <thread>

namespace qtrace::io {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMarker = ".qtrace-tmp-";
constexpr int kAttempts = 16;           // random names tried before giving up
constexpr std::time_t kStaleAge = 3600;  // seconds: older temporaries are stale even if their PID runs

std::string errno_text(int err) { return std::strerror(err); }

fs::path folder_of(const fs::path& path) { return path.parent_path().empty() ? fs::path(".") : path.parent_path(); }

// 64 random bits for attempt k; predictable only under the test-only QTRACE_TEST_TEMP_SEED.
std::uint64_t random_bits(int attempt) {
  if (const char* seed = std::getenv("QTRACE_TEST_TEMP_SEED"); seed && *seed) {
    return std::mt19937_64(std::strtoull(seed, nullptr, 10) + static_cast<unsigned>(attempt))();
  }
  std::random_device rd;  // getrandom() on Linux
  return (std::uint64_t{rd()} << 32) ^ rd();
}

// ".qtrace-tmp-<pid>-<16 hex>" -> pid; 0 when the name is not exactly of that form.
long temp_folder_pid(std::string_view name) {
  if (name.substr(0, kMarker.size()) != kMarker) return 0;
  name.remove_prefix(kMarker.size());
  const std::size_t dash = name.find('-');
  if (dash == 0 || dash == std::string_view::npos || dash > 10 || name.size() != dash + 1 + 16) return 0;
  long pid = 0;
  for (std::size_t i = 0; i < dash; ++i) {
    if (name[i] < '0' || name[i] > '9') return 0;
    pid = pid * 10 + (name[i] - '0');
  }
  for (std::size_t i = dash + 1; i < name.size(); ++i) {
    const char c = name[i];
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return 0;
  }
  return pid;
}

bool process_alive(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

// Removes stale temporary folders from `dir` (the rule is in output_file.hpp). Best effort: what
// cannot be inspected or removed is left alone.
void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const long pid = temp_folder_pid(name);
    if (pid <= 0) continue;
    const int fd = ::open(it->path().c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) continue;  // not a folder (a planted symlink, say): not ours to touch
    struct stat st {};
    const bool ours = ::fstat(fd, &st) == 0 && st.st_uid == ::geteuid();
    // The writer holds the lock for as long as it may use the folder; a killed writer's lock is gone.
    const bool unlocked = ours && ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    const bool old = std::time(nullptr) - st.st_mtime > kStaleAge;
    if (unlocked && (!process_alive(pid) || old)) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);  // does not follow symlinks inside
    }
    ::close(fd);
  }
}

void check_writable(const fs::path& path) {
  std::error_code ec;
  if (path.empty()) throw OutputError("output path is empty");
  if (fs::is_directory(path, ec)) throw OutputError(path.string() + ": is a directory");
  const fs::path dir = folder_of(path);
  if (!fs::is_directory(dir, ec)) throw OutputError(path.string() + ": folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputError(path.string() + ": cannot write to folder " + dir.string() + " (" + errno_text(errno) + ")");
}

// Sleeps QTRACE_TEST_PAUSE_BEFORE_COMMIT_MS milliseconds (tests only).
void test_pause_before_commit() {
  if (const char* ms = std::getenv("QTRACE_TEST_PAUSE_BEFORE_COMMIT_MS"); ms && *ms) {
    std::this_thread::sleep_for(std::chrono::milliseconds(std::strtol(ms, nullptr, 10)));
  }
}

}  // namespace

void check_output_path(const fs::path& path) {
  check_writable(path);
  remove_stale_temporaries(folder_of(path));
}

// A private temporary folder in one output folder, locked while it exists.
struct StagedOutputs::Folder {
  fs::path dir;   // the output folder
  fs::path path;  // dir / ".qtrace-tmp-<pid>-<hex>"
  int fd = -1;    // the private folder, flock()ed

  explicit Folder(const fs::path& output_dir) : dir(output_dir) {
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      char name[64];
      std::snprintf(name, sizeof name, ".qtrace-tmp-%ld-%016llx", static_cast<long>(::getpid()),
                    static_cast<unsigned long long>(random_bits(attempt)));
      const fs::path candidate = dir / name;
      if (::mkdir(candidate.c_str(), 0700) != 0) {
        if (errno == EEXIST) continue;  // taken (by anything, a symlink included): another name
        throw OutputError(candidate.string() + ": cannot create a temporary folder (" + errno_text(errno) + ")");
      }
      fd = ::open(candidate.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
      struct stat st {};
      if (fd < 0 || ::fstat(fd, &st) != 0 || st.st_uid != ::geteuid() || ::flock(fd, LOCK_EX) != 0) {
        const int err = errno;
        if (fd >= 0) ::close(fd);
        fd = -1;
        throw OutputError(candidate.string() + ": the temporary folder was replaced while qtrace opened it (" +
                          errno_text(err) + ")");
      }
      path = candidate;
      return;
    }
    throw OutputError(dir.string() + ": cannot create a temporary folder: " + std::to_string(kAttempts) +
                      " random names were all taken");
  }

  ~Folder() {
    // Whatever is left (temporaries not committed, old files exchanged out) goes with the folder.
    std::error_code ignored;
    if (!path.empty()) fs::remove_all(path, ignored);
    if (fd >= 0) ::close(fd);
  }
  Folder(const Folder&) = delete;
  Folder& operator=(const Folder&) = delete;
};

struct StagedOutputs::Staged {
  fs::path final_path;  // as given
  fs::path key;         // absolute, normal form: to refuse the same output twice
  Folder* folder = nullptr;
  std::string name;     // file name inside folder->path
  fs::path temp() const { return folder->path / name; }
};

StagedOutputs::StagedOutputs() = default;
StagedOutputs::~StagedOutputs() = default;

StagedOutputs::Folder& StagedOutputs::folder_for(const fs::path& dir) {
  for (const auto& f : folders_)
    if (f->dir == dir) return *f;
  folders_.push_back(std::make_unique<Folder>(dir));
  return *folders_.back();
}

void StagedOutputs::stage(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  check_writable(path);
  std::error_code ec;
  const fs::path key = fs::absolute(path, ec).lexically_normal();
  for (const Staged& s : staged_)
    if (s.key == key) throw OutputError(path.string() + ": the same output is written twice");
  Staged s{path, key, &folder_for(folder_of(path)), path.filename().string()};
  const int fd = ::openat(s.folder->fd, s.name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(path.string() + ": cannot create a temporary file (" + errno_text(errno) + ")");
  ::close(fd);
  staged_.push_back(s);
  try {
    write(s.temp());
  } catch (...) {
    ::unlinkat(s.folder->fd, s.name.c_str(), 0);
    staged_.pop_back();
    throw;
  }
}

void StagedOutputs::commit() {
  test_pause_before_commit();
  // Every temporary reaches the disk before any output is replaced.
  for (const Staged& s : staged_) {
    const int fd = ::openat(s.folder->fd, s.name.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) {
      const int err = errno;
      if (fd >= 0) ::close(fd);
      throw OutputError(s.final_path.string() + ": cannot write the temporary file (" + errno_text(err) + ")");
    }
    ::close(fd);
  }
  // A folder put where an output goes since check_output_path() fails here, before any rename
  // (RENAME_EXCHANGE would swap it in).
  for (const Staged& s : staged_) {
    struct stat st {};
    if (::lstat(s.final_path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw OutputError(s.final_path.string() + ": is a directory");
  }
  enum class Done { Exchanged, Created, Replaced };  // how output i was put in place, to undo it
  std::vector<Done> done;
  for (const Staged& s : staged_) {
    const int dir = s.folder->fd;
    // Exchange first: the old file (if any) moves into the private folder, where it can be moved back.
    if (::renameat2(dir, s.name.c_str(), AT_FDCWD, s.final_path.c_str(), RENAME_EXCHANGE) == 0) {
      done.push_back(Done::Exchanged);
      continue;
    }
    int err = errno;
    if (err == ENOENT) {  // no old file: create the output, refusing one that appeared meanwhile
      if (::renameat2(dir, s.name.c_str(), AT_FDCWD, s.final_path.c_str(), RENAME_NOREPLACE) == 0 ||
          (errno == EINVAL && ::renameat(dir, s.name.c_str(), AT_FDCWD, s.final_path.c_str()) == 0)) {
        done.push_back(Done::Created);
        continue;
      }
      err = errno;
    } else if (err == EINVAL) {  // no exchange on this file system: a plain rename, with no way back
      if (::renameat(dir, s.name.c_str(), AT_FDCWD, s.final_path.c_str()) == 0) {
        done.push_back(Done::Replaced);
        continue;
      }
      err = errno;
    }
    // Undo, newest first: old files back in place, new files back into the private folder.
    std::string lost;
    for (std::size_t j = done.size(); j-- > 0;) {
      const Staged& t = staged_[j];
      const bool undone =
          (done[j] == Done::Exchanged &&
           ::renameat2(t.folder->fd, t.name.c_str(), AT_FDCWD, t.final_path.c_str(), RENAME_EXCHANGE) == 0) ||
          (done[j] == Done::Created && ::renameat(AT_FDCWD, t.final_path.c_str(), t.folder->fd, t.name.c_str()) == 0);
      if (!undone) lost += (lost.empty() ? "" : ", ") + t.final_path.string();
    }
    throw OutputError(s.final_path.string() + ": cannot rename the temporary file into place (" + errno_text(err) + ")" +
                      (lost.empty() ? std::string("; no output was changed")
                                    : "; already replaced and not restorable: " + lost));
  }
  staged_.clear();
  folders_.clear();  // removes the private folders and the old files exchanged into them
}

void write_atomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  StagedOutputs outputs;
  outputs.stage(path, write);
  outputs.commit();
}

void write_text_file(StagedOutputs& outputs, const fs::path& path, const std::string& text) {
  outputs.stage(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw OutputError(path.string() + ": write failed (" + errno_text(errno) + ")");
  });
}

void write_text_file(const fs::path& path, const std::string& text) {
  StagedOutputs outputs;
  write_text_file(outputs, path, text);
  outputs.commit();
}

}  // namespace qtrace::io
