// The memory of the node set's processes over a run, sampled from /proc/PID/status (VmRSS, VmHWM), so a soak
// shows whether any node grows.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace ntvarm::launch {

struct ProcessMemory {
  std::uint64_t rss_kb = 0;  // VmRSS: resident now
  std::uint64_t hwm_kb = 0;  // VmHWM: the resident peak so far
};

/// Parses the text of /proc/PID/status; nullopt when VmRSS is missing (a zombie has none).
std::optional<ProcessMemory> parse_proc_status(const std::string& text);
/// The memory of a live process; nullopt when it is gone or unreadable.
std::optional<ProcessMemory> process_memory(pid_t pid);

/// One series per process incarnation (a restarted node gets a new series, "controller#2"): first, last and
/// largest RSS, the peak (VmHWM) and the growth (last - first; and over the second half of the series,
/// which leaves out the start-up, where buffers fill).
class MemoryLog {
 public:
  /// Rows go to `csv_path` as they are sampled: wall_s, sim_time, node, pid, rss_kb, hwm_kb.
  explicit MemoryLog(const std::string& csv_path);
  void add(const std::string& series, pid_t pid, double wall_s, double sim_time, const ProcessMemory& m);
  /// {"controller": {"pid", "samples", "first_rss_kb", "last_rss_kb", "max_rss_kb", "hwm_kb",
  /// "growth_kb", "second_half_growth_kb", "first_wall_s", "last_wall_s"}, ...}
  nlohmann::json summary() const;

 private:
  struct Sample {
    double wall_s = 0.0;
    std::uint64_t rss_kb = 0, hwm_kb = 0;
  };
  struct Series {
    pid_t pid = 0;
    std::vector<Sample> samples;
  };
  std::ofstream csv_;
  std::map<std::string, Series> series_;
};

}  // namespace ntvarm::launch
