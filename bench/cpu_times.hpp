// CPU time as Linux accounts it, for the benchmarks' CPU shares: a process's user + system time
// (/proc/PID/stat, every thread of it) and each CPU's time by state (/proc/stat), whose `steal` column is the
// time the hypervisor ran something else while this virtual CPU wanted to run.
#pragma once

#include <sys/types.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace ntvarm::bench {

inline double clock_tick_s() { return 1.0 / static_cast<double>(sysconf(_SC_CLK_TCK)); }

/// utime + stime of a process in seconds (clock-tick resolution, 10 ms here); empty when it is gone.
inline std::optional<double> process_cpu_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!in || !std::getline(in, text)) return std::nullopt;
  // The command name (field 2) is in parentheses and may hold spaces: fields are counted after its ')'.
  const auto close = text.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {  // fields 3.. : state, ppid, ..., utime (14), stime (15)
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) * clock_tick_s();
}

/// Context switches of a process (voluntary: it blocked, e.g. waiting for a sample; involuntary: it was
/// preempted), summed over its threads that are alive (/proc/PID/task/*/status); empty when it is gone.
struct ContextSwitches {
  double voluntary = 0.0, involuntary = 0.0;
};
inline std::optional<ContextSwitches> process_context_switches(pid_t pid) {
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  std::error_code error;
  ContextSwitches c;
  bool any = false;
  for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
    std::ifstream in(task.path() / "status");
    for (std::string line; std::getline(in, line);) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      const std::string key = line.substr(0, colon);
      if (key == "voluntary_ctxt_switches") c.voluntary += std::stod(line.substr(colon + 1)), any = true;
      if (key == "nonvoluntary_ctxt_switches") c.involuntary += std::stod(line.substr(colon + 1));
    }
  }
  if (!any) return std::nullopt;
  return c;
}

/// One CPU's line of /proc/stat, in seconds.
struct CpuTimes {
  int cpu = -1;
  double busy = 0.0;   // user + nice + system + irq + softirq
  double idle = 0.0;   // idle + iowait
  double steal = 0.0;  // wanted to run, the hypervisor ran something else
};

inline std::vector<CpuTimes> cpu_times() {
  std::ifstream in("/proc/stat");
  std::vector<CpuTimes> out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("cpu", 0) != 0 || line.size() < 4 || line[3] == ' ') continue;  // "cpuN ...", not "cpu "
    std::istringstream s(line.substr(3));
    CpuTimes t;
    unsigned long long user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
    s >> t.cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
    const double tick = clock_tick_s();
    t.busy = static_cast<double>(user + nice + system + irq + softirq) * tick;
    t.idle = static_cast<double>(idle + iowait) * tick;
    t.steal = static_cast<double>(steal) * tick;
    out.push_back(t);
  }
  return out;
}

}  // namespace ntvarm::bench
