#include "ntvarm/node/stop_flag.hpp"

#include <csignal>

namespace ntvarm {

namespace {
std::atomic<bool>* g_flag = nullptr;
extern "C" void on_signal(int) {
  if (g_flag) g_flag->store(true, std::memory_order_relaxed);
}
}  // namespace

StopFlag& StopFlag::process() {
  static StopFlag flag;
  static const bool installed = [] {
    g_flag = &flag.flag_;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return true;
  }();
  (void)installed;
  return flag;
}

}  // namespace ntvarm
