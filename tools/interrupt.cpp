#include "interrupt.hpp"

#include <csignal>

namespace qtrace::cli {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
  if (g_signal) {  // the second one: stop now
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal = sig;
}

}  // namespace

Interrupted::Interrupted()
    : std::runtime_error("interrupted; stopped before writing anything further (no partial file is left)") {}

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    sigaction(sig, &sa, &old);
    // A signal ignored at start stays ignored (a background job of a non-interactive shell, nohup).
    if (old.sa_handler == SIG_IGN) sigaction(sig, &old, nullptr);
  }
}

bool interrupt_requested() { return g_signal != 0; }

void check_interrupted() {
  if (g_signal) throw Interrupted();
}

}  // namespace qtrace::cli
