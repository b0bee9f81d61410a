// The local executor: N point processes at once on this machine (sweep_run.hpp).
#include <poll.h>
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <memory>

#include "ntvarm/launch/child_process.hpp"
#include "ntvarm/launch/json_file.hpp"
#include "ntvarm/launch/placement.hpp"
#include "ntvarm/launch/sweep_run.hpp"
#include "sweep_support.hpp"

namespace ntvarm::launch {

namespace fs = std::filesystem;
using namespace sweep_detail;

SweepOutcome run_sweep_local(const Sweep& sweep, const SweepRunOptions& o) {
  const auto print = printer(o);
  const auto started = Clock::now();
  const FolderLock lock(o.output_dir);
  write_sweep_description(sweep, o.output_dir);
  const std::vector<std::size_t> todo = points_to_run(sweep, o.output_dir, o.rerun_failed);
  const std::size_t n = point_count(sweep);
  const int slots = o.concurrency > 0 ? o.concurrency
                    : sweep.concurrency > 0
                        ? sweep.concurrency
                        : static_cast<int>(std::max<std::size_t>(1, usable_cpus().size()));
  print("sweep " + sweep.name + ": " + std::to_string(n) + " points, " + std::to_string(n - todo.size()) +
        " done already, " + std::to_string(todo.size()) + " to run, " + std::to_string(slots) +
        " at once -> " + o.output_dir);
  // Each point process takes a free domain from the lock table; an inherited fixed id would give every
  // concurrent point the same one.
  ::unsetenv("NTVARM_DOMAIN_ID");

  struct Running {
    std::size_t id;
    std::unique_ptr<ChildProcess> process;
    Clock::time_point started;
    std::deque<std::string> last_lines;
  };
  std::vector<Running> running;
  std::size_t next = 0, finished = 0, with_result = 0;
  bool stopping = false;
  const std::string abs_out = fs::absolute(o.output_dir).string();
  while (next < todo.size() || !running.empty()) {
    if (!stopping && stop_requested(o)) {
      stopping = true;
      print("sweep: stopping " + std::to_string(running.size()) + " running points");
      for (Running& r : running) r.process->send(SIGINT);
    }
    while (!stopping && next < todo.size() && running.size() < static_cast<std::size_t>(slots)) {
      const std::size_t id = todo[next++];
      running.push_back(
          {id,
           std::make_unique<ChildProcess>(
               o.ntv, std::vector<std::string>{"sweep", "--output", abs_out, "--point", std::to_string(id)}),
           Clock::now(),
           {}});
    }
    if (stopping && next < todo.size()) next = todo.size();
    std::vector<pollfd> fds;
    for (Running& r : running)
      if (r.process->output_fd() >= 0) fds.push_back({r.process->output_fd(), POLLIN, 0});
    ::poll(fds.data(), fds.size(), 100);
    for (std::size_t i = 0; i < running.size();) {
      Running& r = running[i];
      for (std::string& line : r.process->read_lines()) {
        r.last_lines.push_back(std::move(line));
        if (r.last_lines.size() > 5) r.last_lines.pop_front();
      }
      const std::optional<ExitStatus> exit = r.process->poll_exit();
      if (!exit) {
        ++i;
        continue;
      }
      ++finished;
      const std::string dir = point_dir(o.output_dir, r.id);
      if (!stopping && !fs::exists(dir + "/point.json")) {
        std::string why = "the point's process ended without a result (" + exit->describe() + ")";
        if (!r.last_lines.empty()) why += ": " + r.last_lines.back();
        record_lost_point(sweep, o.output_dir, r.id, why);
      }
      const auto rec = point_record_from_json(read_json_file(dir + "/point.json"));
      if (rec) ++with_result;
      char wall[32];
      std::snprintf(wall, sizeof wall, "%.1f", seconds_since(r.started));
      print("sweep: point " + std::to_string(r.id) + " " + (rec ? rec->status : "stopped") + " (" +
            describe_point(sweep, sweep_point(sweep, r.id)) + ") " + wall + " s [" +
            std::to_string(finished) + "/" + std::to_string(todo.size()) + "]" +
            (rec && !rec->error.empty() ? ": " + rec->error : ""));
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  SweepOutcome out = gather_sweep(sweep, o.output_dir);
  out.ran = with_result;  // the stopped points did not run to a result
  out.skipped = n - todo.size();
  out.stopped = stopping;
  out.wall_time_s = seconds_since(started);
  return out;
}

}  // namespace ntvarm::launch
