// Cooperative shutdown of a node on SIGINT/SIGTERM: the signal handler only sets an atomic flag that the
// node's loop polls, so every RAII entity is torn down normally.
#pragma once

#include <atomic>

namespace ntvarm {

class StopFlag {
 public:
  /// The process's flag, with SIGINT and SIGTERM handlers installed on first use. (Signals are per process,
  /// so this is the one place that needs process-wide state.)
  static StopFlag& process();

  bool requested() const { return flag_.load(std::memory_order_relaxed); }
  void request() { flag_.store(true, std::memory_order_relaxed); }

 private:
  StopFlag() = default;
  std::atomic<bool> flag_{false};
};

}  // namespace ntvarm
