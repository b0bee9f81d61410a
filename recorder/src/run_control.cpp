#include "ntvarm/recorder/run_control.hpp"

#include <signal.h>

#include <cstring>

namespace ntvarm::recorder {

namespace {
// Signal handlers can only reach process-wide state; RunControl's members are lock-free atomics.
RunControl* g_control = nullptr;

void on_signal(int sig) {
  if (g_control == nullptr) return;
  switch (sig) {
    case SIGINT:
    case SIGTERM:
      g_control->request_stop();
      break;
    case SIGUSR1:
      g_control->pause();
      break;
    case SIGUSR2:
      g_control->resume();
      break;
    case SIGHUP:
      g_control->request_step();
      break;
    default:
      break;
  }
}
}  // namespace

void install_signal_handlers(RunControl& control) {
  g_control = &control;
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGUSR1, SIGUSR2, SIGHUP}) sigaction(sig, &sa, nullptr);
}

}  // namespace ntvarm::recorder
