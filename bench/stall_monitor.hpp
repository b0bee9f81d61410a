// Times a CPU of this machine did not run a top-priority thread for longer than a threshold: on each CPU a
// pinned thread under SCHED_FIFO 99 (when permitted) wakes every `period` (2 ms by default) and notes how
// late it woke. A stall is seen only if it spans one of those wake-ups: all stalls longer than the period, a
// shorter one d with a chance of about d / period, and from the wake-up it delayed on. On this
// testbed (a VM on a shared host, its vCPUs host threads) a vCPU is descheduled for ~100 ms now and then
// under load; whatever runs on it then stops, real-time or not. Benchmarks report these stalls so that a bad
// percentile or a deadline miss can be told from a bad program. Shared by bench_recorder and bench_loop.
#pragma once

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace ntvarm::bench {

/// CLOCK_REALTIME in ns: the clock the nodes stamp their samples with.
inline std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

class StallMonitor {
 public:
  struct Stall {
    std::uint64_t start_ns, end_ns;  // CLOCK_REALTIME
    int cpu;
  };
  // One monitoring thread pinned to each CPU this process may run on.
  explicit StallMonitor(std::chrono::nanoseconds threshold,
                        std::chrono::nanoseconds period = std::chrono::milliseconds(2))
      : threshold_(threshold), period_(period) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    sched_getaffinity(0, sizeof allowed, &allowed);
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
      if (CPU_ISSET(cpu, &allowed)) threads_.emplace_back([this, cpu] { run(cpu); });
    }
  }
  ~StallMonitor() { stop(); }
  StallMonitor(const StallMonitor&) = delete;
  StallMonitor& operator=(const StallMonitor&) = delete;
  void stop() {
    stop_ = true;
    for (std::thread& t : threads_) {
      if (t.joinable()) t.join();
    }
  }
  // Every monitoring thread got SCHED_FIFO 99 (else they are ordinary threads and see ordinary delays too).
  bool realtime() const { return realtime_threads_ == threads_.size(); }
  // Stalls that overlap [from, to].
  std::vector<Stall> between(std::uint64_t from, std::uint64_t to) const {
    std::lock_guard lock(mutex_);
    std::vector<Stall> out;
    for (const Stall& s : stalls_) {
      if (s.end_ns >= from && s.start_ns <= to) out.push_back(s);
    }
    return out;
  }

 private:
  void run(int cpu) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    pthread_setaffinity_np(pthread_self(), sizeof one, &one);
    sched_param p{};
    p.sched_priority = sched_get_priority_max(SCHED_FIFO);
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0) ++realtime_threads_;
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    while (!stop_) {
      next.tv_nsec += period_.count();
      while (next.tv_nsec >= 1000000000) {
        next.tv_nsec -= 1000000000;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const std::int64_t late = (now.tv_sec - next.tv_sec) * 1000000000LL + (now.tv_nsec - next.tv_nsec);
      if (late > threshold_.count()) {
        const std::uint64_t end = realtime_ns();
        std::lock_guard lock(mutex_);
        stalls_.push_back({end - static_cast<std::uint64_t>(late), end, cpu});
        next = now;  // no burst of catch-up wake-ups
      }
    }
  }
  std::chrono::nanoseconds threshold_, period_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> realtime_threads_{0};
  mutable std::mutex mutex_;
  std::vector<Stall> stalls_;
  std::vector<std::thread> threads_;
};

}  // namespace ntvarm::bench
