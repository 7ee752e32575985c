#pragma once
// Output files are never half-written, and a planted symlink cannot redirect them. Each output is
// written under a temporary name and renamed into place when complete; several outputs can be
// staged and committed together, so that a failure before the commit leaves every old file as it
// was.
//
// Temporaries (docs/reliability.md): a private folder beside the outputs,
//     <output folder>/.qtrace-tmp-<pid>-<16 random hex digits>
// created with mkdir (mode 0700; mkdir fails on any existing name, symlinks included, and then
// the next random name is tried), holding each output under its final file name, created with
// O_CREAT|O_EXCL|O_NOFOLLOW and mode 0644 less the umask before the writer opens it. Image writers
// (OpenImageIO) open files by name; inside a folder that only this user can write to, that name
// cannot be swapped for a symlink. The writer holds an flock() on its folder while it exists.
//
// Stale temporaries, left by a qtrace that was killed: check_output_path() removes, from the
// output's folder, entries named exactly like the folder above that are folders owned by this
// user, not locked by a live process, and whose embedded PID is not alive or that are more than
// an hour old (a PID can be reused).
//
// For tests only: QTRACE_TEST_PAUSE_BEFORE_COMMIT_MS=N sleeps N ms after every output is staged
// and before the first rename (so a test can kill qtrace in between); QTRACE_TEST_TEMP_SEED=S
// makes the random part of the folder name predictable: attempt k uses the first value of
// std::mt19937_64(S + k).
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace qtrace::io {

// An output could not be written. what() names the file and the reason. Exit code 2.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Fails early (before any GPU work) if `path` cannot be created: missing folder, no permission,
// or a folder in the way. Removes stale temporaries from that folder (see above).
void check_output_path(const std::filesystem::path& path);

// A set of outputs written together: stage() writes each output's temporary, commit() renames
// them all. Until commit() succeeds no output file is touched; destroying the set without a
// commit (an exception, a failed write) removes every temporary.
class StagedOutputs {
 public:
  StagedOutputs();
  ~StagedOutputs();
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;

  // Calls write(temp), where temp is a fresh empty file with the file name (and so the extension)
  // of `path`, in a private folder beside it. Throws OutputError when the temporary cannot be
  // made or the same path is staged twice; whatever write() throws propagates.
  void stage(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);

  // Renames every staged temporary onto its output. The renames are atomic one by one (each
  // output is either its old or its new file, never a partial one); if one fails, the outputs
  // already renamed get their old files back where the file system can exchange names
  // (renameat2 RENAME_EXCHANGE: ext4, xfs, btrfs, tmpfs), and OutputError says what happened.
  void commit();

 private:
  struct Folder;
  struct Staged;
  Folder& folder_for(const std::filesystem::path& dir);
  std::vector<std::unique_ptr<Folder>> folders_;
  std::vector<Staged> staged_;
};

// One output through StagedOutputs: write(temp), then rename.
void write_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);

void write_text_file(const std::filesystem::path& path, const std::string& text);
void write_text_file(StagedOutputs& outputs, const std::filesystem::path& path, const std::string& text);

}  // namespace qtrace::io
