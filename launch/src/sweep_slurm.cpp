// The slurm executor: the points to run as one Slurm job array, gathered when it ends (sweep_run.hpp).
#include <poll.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "ntvarm/launch/child_process.hpp"
#include "ntvarm/launch/sweep_run.hpp"
#include "sweep_support.hpp"

namespace ntvarm::launch {
namespace {

namespace fs = std::filesystem;
using namespace sweep_detail;

std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    const fs::path candidate = fs::path(d.empty() ? "." : d) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  throw std::runtime_error(name + " is not on PATH (the slurm executor needs the Slurm client commands)");
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CommandResult {
  ExitStatus exit;
  std::vector<std::string> lines;  // stdout and stderr, non-empty lines
};

// Runs a Slurm client command to its end.
CommandResult run_command(const std::string& program, const std::vector<std::string>& args) {
  ChildProcess p(find_program(program), args);
  CommandResult r;
  std::optional<ExitStatus> exit;
  while (!(exit = p.poll_exit()) || p.output_fd() >= 0) {
    if (p.output_fd() >= 0) {
      pollfd fd{p.output_fd(), POLLIN, 0};
      ::poll(&fd, 1, 100);
    } else {
      ::usleep(10000);
    }
    for (std::string& line : p.read_lines())
      if (!line.empty()) r.lines.push_back(std::move(line));
  }
  r.exit = *exit;
  return r;
}

// Whether the job has left the queue: squeue lists pending, running and completing jobs only, and forgets
// a job some time after its end ("Invalid job id"). Empty when squeue failed otherwise (ask again).
std::optional<bool> job_ended(const std::string& job) {
  const CommandResult r = run_command("squeue", {"-h", "-j", job, "-o", "%i"});
  if (r.exit.success()) return r.lines.empty();
  for (const std::string& line : r.lines)
    if (line.find("Invalid job id") != std::string::npos) return true;
  return std::nullopt;
}

// How often the queue is asked whether the array has ended.
constexpr double kQueuePollPeriod = 2.0;

}  // namespace

std::string array_ranges(const std::vector<std::size_t>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(ids[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(ids[j]);
    }
    i = j + 1;
  }
  return out;
}

SweepOutcome run_sweep_slurm(const Sweep& sweep, const SweepRunOptions& o) {
  const auto print = printer(o);
  const auto started = Clock::now();
  const FolderLock lock(o.output_dir);
  write_sweep_description(sweep, o.output_dir);
  const std::vector<std::size_t> todo = points_to_run(sweep, o.output_dir, o.rerun_failed);
  const std::size_t n = point_count(sweep);
  if (todo.empty()) {
    print("sweep " + sweep.name + ": all " + std::to_string(n) + " points done already");
    SweepOutcome out = gather_sweep(sweep, o.output_dir);
    out.skipped = n;
    out.wall_time_s = seconds_since(started);
    return out;
  }
  const fs::path out_dir = fs::absolute(o.output_dir).lexically_normal();
  const fs::path slurm_dir = out_dir / "slurm";
  fs::create_directories(slurm_dir);
  // The points that run again lose their old folders now, so a task's result is never mistaken for an old
  // one.
  for (const std::size_t id : todo) fs::remove_all(point_dir(o.output_dir, id));
  const std::string script = (slurm_dir / "array.sh").string();
  {
    std::ofstream s(script);
    s << "#!/bin/sh\n"
      << "# One task per sweep point: `ntv sweep --point` runs it into the shared sweep folder.\n"
      << "unset NTVARM_DOMAIN_ID  # each task takes a free DDS domain of its node\n"
      << "exec " << shell_quote(o.ntv) << " sweep --output " << shell_quote(out_dir.string())
      << " --point \"$SLURM_ARRAY_TASK_ID\"\n";
  }
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  std::vector<std::string> args{"--parsable",
                                "--job-name=ntv-sweep-" + sweep.name,
                                "--array=" + array_ranges(todo),
                                "--cpus-per-task=" + std::to_string(sweep.slurm.cpus_per_task),
                                "--output=" + (slurm_dir / "task-%a.out").string(),
                                "--chdir=" + out_dir.string()};
  if (!sweep.slurm.partition.empty()) args.push_back("--partition=" + sweep.slurm.partition);
  if (!sweep.slurm.time.empty()) args.push_back("--time=" + sweep.slurm.time);
  args.insert(args.end(), sweep.slurm.options.begin(), sweep.slurm.options.end());
  args.push_back(script);
  print("sweep " + sweep.name + ": " + std::to_string(n) + " points, " + std::to_string(n - todo.size()) +
        " done already; submitting " + std::to_string(todo.size()) + " as a Slurm array (" + script + ")");
  const CommandResult submitted = run_command("sbatch", args);
  std::string job;
  for (const std::string& line : submitted.lines) {
    if (job.empty() && std::isdigit(static_cast<unsigned char>(line[0])))
      job = line.substr(0, line.find(';'));
    else
      print("sbatch: " + line);
  }
  if (!submitted.exit.success() || job.empty()) {
    throw std::runtime_error("sbatch refused the array: " +
                             (submitted.lines.empty() ? submitted.exit.describe() : submitted.lines.back()));
  }
  print("sweep: Slurm job " + job + " submitted");
  bool cancelled = false;
  if (o.wait) {
    // The array has ended when the job has left the queue; its tasks wrote their results by then.
    auto last_report = Clock::now();
    for (;;) {
      const auto asked = Clock::now();
      while (seconds_since(asked) < kQueuePollPeriod) {
        if (!cancelled && stop_requested(o)) {
          cancelled = true;
          print("sweep: cancelling Slurm job " + job);
          run_command("scancel", {job});
        }
        ::usleep(100000);
      }
      if (const std::optional<bool> ended = job_ended(job); ended && *ended) break;
      if (seconds_since(last_report) > 5.0) {
        last_report = Clock::now();
        std::size_t done = 0;
        for (const std::size_t id : todo) done += fs::exists(point_dir(o.output_dir, id) + "/point.json");
        print("sweep: Slurm job " + job + ": " + std::to_string(done) + "/" + std::to_string(todo.size()) +
              " points done");
      }
    }
  }
  SweepOutcome out;
  if (o.wait) {
    for (const std::size_t id : todo) {
      if (!cancelled) {
        record_lost_point(sweep, o.output_dir, id,
                          "Slurm task " + std::to_string(id) + " of job " + job +
                              " left no result (see slurm/task-" + std::to_string(id) + ".out)");
      }
    }
    out = gather_sweep(sweep, o.output_dir);
  } else {
    print("sweep: not waiting; `ntv sweep FILE --gather` writes sweep.csv once job " + job + " has ended");
    out.points = n;
  }
  out.ran = todo.size();
  out.skipped = n - todo.size();
  out.stopped = cancelled;
  out.wall_time_s = seconds_since(started);
  return out;
}

}  // namespace ntvarm::launch
