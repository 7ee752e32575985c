#pragma once
// Ctrl-C (SIGINT) and SIGTERM for long commands: the first one asks the command to stop at its
// next check point (between the chunks of a field build, between the methods of a render, between
// the rows of a bench), so that it unwinds, removes its staged temporaries and writes no partial
// file; the command then exits with kExitInterrupted. A second signal ends the process at once
// (the default action): what it leaves is a staged temporary folder, which the next run that
// writes into that folder removes (tools/output_file.hpp).
#include <stdexcept>

namespace qtrace::cli {

constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report it

class Interrupted : public std::runtime_error {
 public:
  Interrupted();
};

// Installs the handlers (main, before anything else).
void install_interrupt_handler();
// Throws Interrupted once a signal has arrived.
void check_interrupted();
// Whether one has (for loops that end normally on it: `view` closes its window).
bool interrupt_requested();

}  // namespace qtrace::cli
