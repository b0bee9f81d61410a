#pragma once
// Pause/resume/step/stop requests for a running record or play, set from signal handlers, a keyboard thread
// or a test; the loops poll them. Signals (install_signal_handlers):
//   SIGINT, SIGTERM  stop (the file is finished properly)
//   SIGUSR1          pause      SIGUSR2  resume
//   SIGHUP           step: while paused, play publishes the next message (record ignores it)
#include <atomic>
#include <cstdint>

namespace ntvarm::recorder {

class RunControl {
 public:
  bool stop_requested() const { return stop_.load(); }
  bool paused() const { return paused_.load(); }
  void request_stop() { stop_.store(true); }
  void pause() { paused_.store(true); }
  void resume() { paused_.store(false); }
  void toggle_pause() { paused_.store(!paused_.load()); }
  void request_step() { steps_.fetch_add(1); }
  // True (once per request) when a step was requested.
  bool take_step() {
    std::uint32_t n = steps_.load();
    while (n > 0) {
      if (steps_.compare_exchange_weak(n, n - 1)) return true;
    }
    return false;
  }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<bool> paused_{false};
  std::atomic<std::uint32_t> steps_{0};
};

// Routes the signals above to `control` (one per process; signals are process-wide).
void install_signal_handlers(RunControl& control);

}  // namespace ntvarm::recorder
