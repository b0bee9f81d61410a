// Times a CPU of this machine did not run a top-priority thread for longer than a threshold: on each CPU a
// pinned thread under SCHED_FIFO 99 (when permitted) wakes every `period` (2 ms by default) and notes how
// late it woke. A stall is seen only if it spans one of those wake-ups: all stalls longer than the period, a
// shorter one d with a chance of about d / period, and from the wake-up it delayed on. On this
// testbed (a VM on a shared host, its vCPUs host threads) a vCPU is descheduled for ~100 ms now and then
// under load; whatever runs on it then stops, real-time or not. Benchmarks report these stalls so that a bad
// percentile or a deadline miss can be told from a bad program. Shared by bench_recorder and bench_loop.
//
// A CPU can also run slowly without stopping (the host shares the vCPU's core, or takes it for many short
// slices): after each wake-up the thread times a fixed arithmetic probe of about 5 us, and a probe that
// takes over 4 times its usual time, and at least 40 us more, is a slowdown. Slowdowns are kept apart
// from stalls: a slowdown's span is the probe's, not the time the CPU ran slowly.
#pragma once

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cstdint>
#include <mutex>
#include <thread>
#include <utility>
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
  struct Slowdown {
    std::uint64_t start_ns, end_ns;  // CLOCK_REALTIME: the probe's run
    int cpu;
    double factor;  // the probe's time over its usual time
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
    return overlapping(stalls_, from, to);
  }
  // Slowdowns that overlap [from, to].
  std::vector<Slowdown> slowdowns_between(std::uint64_t from, std::uint64_t to) const {
    return overlapping(slowdowns_, from, to);
  }

 private:
  template <typename T>
  std::vector<T> overlapping(const std::vector<T>& list, std::uint64_t from, std::uint64_t to) const {
    std::lock_guard lock(mutex_);
    std::vector<T> out;
    for (const T& s : list) {
      if (s.end_ns >= from && s.start_ns <= to) out.push_back(s);
    }
    return out;
  }

  static std::int64_t monotonic_ns() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
  }

  // A chain of dependent multiplications: its time depends on the CPU's speed only (no memory).
  static void probe(std::uint64_t iterations) {
    std::uint64_t x = 1;
    for (std::uint64_t i = 0; i < iterations; ++i) x = x * 6364136223846793005ull + 1442695040888963407ull;
    asm volatile("" : : "r"(x));
  }

  static std::int64_t time_probe(std::uint64_t iterations) {
    const std::int64_t a = monotonic_ns();
    probe(iterations);
    return monotonic_ns() - a;
  }

  // Iterations for about 5 us and their usual time (the median of 51 runs) on this CPU.
  static std::pair<std::uint64_t, std::int64_t> calibrate_probe() {
    std::int64_t fastest = INT64_MAX;
    for (int i = 0; i < 50; ++i) fastest = std::min(fastest, std::max<std::int64_t>(1, time_probe(1000)));
    const std::uint64_t iterations = std::max<std::uint64_t>(1000, 5000 * 1000 / fastest);
    std::vector<std::int64_t> times;
    for (int i = 0; i < 51; ++i) times.push_back(time_probe(iterations));
    std::nth_element(times.begin(), times.begin() + 25, times.end());
    return {iterations, std::max<std::int64_t>(1, times[25])};
  }

  void run(int cpu) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    pthread_setaffinity_np(pthread_self(), sizeof one, &one);
    sched_param p{};
    p.sched_priority = sched_get_priority_max(SCHED_FIFO);
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0) ++realtime_threads_;
    const auto [iterations, usual_ns] = calibrate_probe();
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
      const std::int64_t took = time_probe(iterations);
      if (took > 4 * usual_ns && took - usual_ns > 40000) {
        const std::uint64_t end = realtime_ns();
        std::lock_guard lock(mutex_);
        slowdowns_.push_back({end - static_cast<std::uint64_t>(took), end, cpu,
                              static_cast<double>(took) / static_cast<double>(usual_ns)});
      }
    }
  }
  std::chrono::nanoseconds threshold_, period_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> realtime_threads_{0};
  mutable std::mutex mutex_;
  std::vector<Stall> stalls_;
  std::vector<Slowdown> slowdowns_;
  std::vector<std::thread> threads_;
};

}  // namespace ntvarm::bench
