#include "progress.hpp"

#include <cerrno>
#include <cstdio>

#include <sys/ioctl.h>
#include <unistd.h>

namespace qtrace::cli {
namespace {
constexpr auto kMinRedraw = std::chrono::milliseconds(200);
constexpr const char* kEraseToEnd = "\x1b[K";  // ANSI EL 0: clear from the cursor to the end of the line
}  // namespace

Progress::Progress(bool enabled) : Progress(enabled, STDERR_FILENO) {}

Progress::Progress(bool enabled, int fd)
    : fd_(fd), active_(enabled && ::isatty(fd) == 1), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

Progress::~Progress() { finish(); }

bool Progress::terminal_attached() { return ::isatty(STDERR_FILENO) == 1; }

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string Progress::format_seconds(double s) {
  char buf[48];
  if (s < 10)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else
    std::snprintf(buf, sizeof buf, "%d min %02d s", int(s) / 60, int(s) % 60);
  return buf;
}

void Progress::write_all(const std::string& bytes) {
  // stdout may hold buffered text meant to appear before this line (a pipe-less terminal flushes it
  // at each newline, but not a partial line).
  std::fflush(stdout);
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {  // a terminal that went away: stop drawing rather than fail the command
      active_ = false;
      return;
    }
    p += n;
    left -= std::size_t(n);
  }
}

void Progress::update(const std::string& text) {
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (shown_ && now - last_draw_ < kMinRedraw) return;
  std::string line = text;
  winsize ws{};
  // One column less than the width: writing into the last column makes some terminals wrap.
  if (::ioctl(fd_, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1 && line.size() >= ws.ws_col) line.resize(ws.ws_col - 1);
  write_all("\r" + line + kEraseToEnd);
  shown_ = true;
  last_draw_ = now;
}

void Progress::finish() {
  if (!active_ || !shown_) return;
  write_all(std::string("\r") + kEraseToEnd);
  shown_ = false;
}

}  // namespace qtrace::cli
