// A hostile participant for the tests: it finds a run by the NodeStatus of its plant, joins that run's
// partition and answers every loop sample it sees (states, commands, estimates) with mutated copies from its
// own writers: NaN and huge values in every field, huge, NaN-bit-pattern and backwards steps, plausible
// forgeries (the same step, other values; the next estimate stamp, early) and truncated CDR.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

namespace ntvarm::test {

struct FloodCounts {
  std::uint64_t seen = 0, sent = 0;
};

class LoopFlooder {
 public:
  /// Starts flooding once a plant of `robot_id` is ready on `domain` (waits up to 60 s for it).
  LoopFlooder(std::uint32_t domain, std::uint32_t robot_id = 0);
  ~LoopFlooder();
  LoopFlooder(const LoopFlooder&) = delete;
  LoopFlooder& operator=(const LoopFlooder&) = delete;

  /// Stops; what it saw and sent.
  FloodCounts stop();
  const std::string& run_id() const { return run_id_; }

 private:
  void run(std::uint32_t domain, std::uint32_t robot_id);

  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> seen_{0}, sent_{0};
  std::string run_id_;
  std::thread thread_;
};

}  // namespace ntvarm::test
