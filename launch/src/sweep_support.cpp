// What the sweep's point runner and executors share (sweep_support.hpp).
#include "sweep_support.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace ntvarm::launch::sweep_detail {

namespace fs = std::filesystem;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::function<void(const std::string&)> printer(const SweepRunOptions& o) {
  if (o.print) return o.print;
  return [](const std::string& line) { std::cerr << line << "\n"; };
}

bool stop_requested(const SweepRunOptions& o) { return o.stop_requested && o.stop_requested(); }

std::string point_dir(const std::string& output_dir, std::size_t id) {
  return (fs::path(output_dir) / "points" / point_folder(id)).string();
}

std::string describe_point(const Sweep& s, const SweepPoint& p) {
  std::string out;
  for (std::size_t k = 0; k < s.axes.size(); ++k) out += (k ? ", " : "") + s.axes[k].name + "=" + p.values[k];
  return out;
}

void write_record(const std::string& point_dir, const PointRecord& r) {
  const std::string tmp = point_dir + "/point.json.tmp";
  {
    std::ofstream out(tmp);
    out << to_json(r).dump(1) << "\n";
  }
  fs::rename(tmp, point_dir + "/point.json");
}

void record_lost_point(const Sweep& s, const std::string& output_dir, std::size_t id,
                       const std::string& why) {
  const std::string dir = point_dir(output_dir, id);
  if (fs::exists(dir + "/point.json")) return;
  fs::create_directories(dir);
  PointRecord r;
  r.id = id;
  r.status = "error";
  r.error = why;
  r.overrides = sweep_point(s, id).overrides;
  r.digest = scenario_digest(s.scenario);
  write_record(dir, r);
}

FolderLock::FolderLock(const std::string& output_dir) {
  fs::create_directories(output_dir);
  const std::string path = (fs::path(output_dir) / "sweep.lock").string();
  fd_ = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (fd_ >= 0) ::close(fd_);
    throw std::runtime_error("another sweep is running in " + output_dir + " (" + path + " is locked)");
  }
}

FolderLock::~FolderLock() { ::close(fd_); }

}  // namespace ntvarm::launch::sweep_detail
