#pragma once
// A progress line for long operations of the command line (`render`, `field`, `bench`): one line
// on stderr that is redrawn in place ("\r", the text, then "erase to the end of the line"), at most
// about five times a second, and erased by finish(). Only on a terminal: when stderr is a pipe or a
// file (scripts, CI, the tests) nothing at all is written, so logs never fill with redraws.
#include <chrono>
#include <string>

namespace qtrace::cli {

class Progress {
 public:
  // Draws only when `enabled` (not --quiet) and stderr is a terminal.
  explicit Progress(bool enabled);
  // The same on another descriptor (tests: a pseudo-terminal); `enabled` is still ANDed with isatty(fd).
  Progress(bool enabled, int fd);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Shows `text`, cut to the terminal's width so that it never wraps. A redraw of a visible line
  // within 200 ms of the last one is skipped; the first line after construction or finish() is
  // always drawn.
  void update(const std::string& text);
  // Erases the line (if one is shown), so that ordinary output can follow; update() may draw again.
  void finish();

  bool active() const { return active_; }
  // Seconds since construction, for the texts.
  double elapsed_s() const;
  // "3.1 s", "12 s", "2 min 05 s".
  static std::string format_seconds(double seconds);

  // isatty(STDERR_FILENO).
  static bool terminal_attached();

 private:
  void write_all(const std::string& bytes);
  int fd_;
  bool active_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace qtrace::cli
