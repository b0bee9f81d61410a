// What the sweep's point runner and executors share (private to launch/src).
#pragma once

#include <chrono>
#include <functional>
#include <string>

#include "ntvarm/launch/sweep.hpp"
#include "ntvarm/launch/sweep_run.hpp"

namespace ntvarm::launch::sweep_detail {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t);
/// options.print, or lines to stderr.
std::function<void(const std::string&)> printer(const SweepRunOptions& options);
bool stop_requested(const SweepRunOptions& options);

/// output_dir/points/NNNN
std::string point_dir(const std::string& output_dir, std::size_t id);
/// "kp=100, kv=10"
std::string describe_point(const Sweep& sweep, const SweepPoint& point);
/// Writes point_dir/point.json (through a temporary file: a point killed while writing leaves no half
/// record).
void write_record(const std::string& point_dir, const PointRecord& record);
/// A point's process that ended without a result: an `error` record (not final: it runs again on resume).
void record_lost_point(const Sweep& sweep, const std::string& output_dir, std::size_t id,
                       const std::string& why);

/// Held while a sweep runs in a folder: a second sweep into the same folder would run its points twice.
class FolderLock {
 public:
  explicit FolderLock(const std::string& output_dir);  // throws when another sweep holds it
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  int fd_ = -1;
};

}  // namespace ntvarm::launch::sweep_detail
