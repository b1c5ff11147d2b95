/// \file stop_signals.cpp
#include "apps/stop_signals.hpp"

#include <unistd.h>

#include <csignal>

namespace reefsph {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_signal != 0) {
    // The second: what the signal would have done without us.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal = sig;
  static const char msg[] =
      "\nreefsph: signal received: stopping after this step with a checkpoint (a second signal stops at once)\n";
  // write(2) is async-signal-safe; its result has nowhere to go.
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
}

}  // namespace

void install_stop_signals() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A file-size limit (ulimit -f) then fails the write that passes it, which
  // the run reports like a full disk, instead of killing the process
  // without a word.
  std::signal(SIGXFSZ, SIG_IGN);
}

int stop_signal() { return static_cast<int>(g_signal); }

}  // namespace reefsph
