#include "ntvarm/launch/process_memory.hpp"

#include <algorithm>
#include <sstream>

namespace ntvarm::launch {

std::optional<ProcessMemory> parse_proc_status(const std::string& text) {
  ProcessMemory m;
  bool rss = false;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    // "VmRSS:	   12345 kB"
    const auto value = [&](const char* key, std::uint64_t& out) {
      const std::size_t n = std::char_traits<char>::length(key);
      if (line.compare(0, n, key) != 0) return false;
      try {
        out = std::stoull(line.substr(n));
      } catch (const std::exception&) {
        return false;
      }
      return true;
    };
    rss = value("VmRSS:", m.rss_kb) || rss;
    value("VmHWM:", m.hwm_kb);
  }
  if (!rss) return std::nullopt;
  return m;
}

std::optional<ProcessMemory> process_memory(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  return parse_proc_status(text.str());
}

MemoryLog::MemoryLog(const std::string& csv_path) : csv_(csv_path) {
  csv_ << "wall_s,sim_time,node,pid,rss_kb,hwm_kb\n";
}

void MemoryLog::add(const std::string& series, pid_t pid, double wall_s, double sim_time,
                    const ProcessMemory& m) {
  Series& s = series_[series];
  s.pid = pid;
  s.samples.push_back({wall_s, m.rss_kb, m.hwm_kb});
  csv_ << wall_s << ',' << sim_time << ',' << series << ',' << pid << ',' << m.rss_kb << ',' << m.hwm_kb
       << '\n';
  csv_.flush();  // a run that is killed keeps what was sampled
}

nlohmann::json MemoryLog::summary() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, s] : series_) {
    if (s.samples.empty()) continue;
    const Sample& first = s.samples.front();
    const Sample& last = s.samples.back();
    const Sample& middle = s.samples[s.samples.size() / 2];
    std::uint64_t max_rss = 0, hwm = 0;
    for (const Sample& x : s.samples) {
      max_rss = std::max(max_rss, x.rss_kb);
      hwm = std::max(hwm, x.hwm_kb);
    }
    const auto growth = [](const Sample& a, const Sample& b) {
      return static_cast<std::int64_t>(b.rss_kb) - static_cast<std::int64_t>(a.rss_kb);
    };
    out[name] = {{"pid", s.pid},
                 {"samples", s.samples.size()},
                 {"first_rss_kb", first.rss_kb},
                 {"last_rss_kb", last.rss_kb},
                 {"max_rss_kb", max_rss},
                 {"hwm_kb", hwm},
                 {"growth_kb", growth(first, last)},
                 {"second_half_growth_kb", growth(middle, last)},
                 {"first_wall_s", first.wall_s},
                 {"last_wall_s", last.wall_s}};
  }
  return out;
}

}  // namespace ntvarm::launch
