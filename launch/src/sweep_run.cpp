// The point runner and the two executors of a sweep (see sweep_run.hpp).
#include "ntvarm/launch/sweep_run.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "ntvarm/launch/child_process.hpp"
#include "ntvarm/launch/json_file.hpp"
#include "ntvarm/launch/launcher.hpp"
#include "ntvarm/launch/placement.hpp"
#include "ntvarm/launch/scenario.hpp"
#include "ntvarm/launch/scenario_overrides.hpp"
#include "ntvarm/node/yaml_fields.hpp"
#include "ntvarm/transport/loopback_config.hpp"

namespace ntvarm::launch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::function<void(const std::string&)> printer(const SweepRunOptions& o) {
  if (o.print) return o.print;
  return [](const std::string& line) { std::cerr << line << "\n"; };
}

bool stop(const SweepRunOptions& o) { return o.stop_requested && o.stop_requested(); }

// Written to a temporary name and renamed: a point killed while writing leaves no half record.
void write_record(const std::string& point_dir, const PointRecord& r) {
  const std::string tmp = point_dir + "/point.json.tmp";
  {
    std::ofstream out(tmp);
    out << to_json(r).dump(1) << "\n";
  }
  fs::rename(tmp, point_dir + "/point.json");
}

std::string point_dir(const std::string& output_dir, std::size_t id) {
  return (fs::path(output_dir) / "points" / point_folder(id)).string();
}

std::string describe_point(const Sweep& s, const SweepPoint& p) {
  std::string out;
  for (std::size_t k = 0; k < s.axes.size(); ++k) out += (k ? ", " : "") + s.axes[k].name + "=" + p.values[k];
  return out;
}

// A point's process that ended without a result: an `error` record (not final: it runs again on resume).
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

// Held while a sweep runs in a folder: a second sweep into the same folder would run its points twice.
class FolderLock {
 public:
  explicit FolderLock(const std::string& output_dir) {
    fs::create_directories(output_dir);
    const std::string path = (fs::path(output_dir) / "sweep.lock").string();
    fd_ = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (fd_ >= 0) ::close(fd_);
      throw std::runtime_error("another sweep is running in " + output_dir + " (" + path + " is locked)");
    }
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() { ::close(fd_); }

 private:
  int fd_ = -1;
};

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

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

void write_sweep_description(const Sweep& sweep, const std::string& output_dir) {
  fs::create_directories(fs::path(output_dir) / "points");
  json d = sweep_description(sweep);
  d["digest"] = scenario_digest(sweep.scenario);
  const std::string path = (fs::path(output_dir) / "sweep.json").string();
  {
    std::ofstream out(path + ".tmp");
    out << d.dump(1) << "\n";
  }
  fs::rename(path + ".tmp", path);
}

int run_point(const std::string& output_dir, std::size_t id, const std::string& bin_dir,
              const std::function<bool()>& stop_requested) {
  const json d = read_json_file((fs::path(output_dir) / "sweep.json").string());
  if (!d.is_object() || !d.contains("points") || id >= d["points"].size()) {
    std::cerr << "ntv sweep: " << output_dir << "/sweep.json has no point " << id << "\n";
    return 2;
  }
  const std::string scenario_path = d["scenario"].get<std::string>();
  PointRecord r;
  r.id = id;
  r.overrides = d["points"][id]["overrides"].get<std::vector<std::string>>();
  r.digest = d["digest"].get<std::string>();
  const std::string dir = point_dir(output_dir, id);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream log(dir + "/point.log");
  const auto started = Clock::now();

  Scenario scenario;
  try {
    YAML::Node doc = load_yaml_file(scenario_path);
    apply_overrides(doc, r.overrides);
    scenario = parse_scenario(doc, scenario_path, fs::path(scenario_path).parent_path().string());
  } catch (const std::exception& e) {
    r.status = "refused";
    r.error = e.what();
    log << "scenario refused: " << r.error << "\n";
    write_record(dir, r);
    return 0;
  }
  LaunchOptions lo;
  lo.bin_dir = bin_dir;
  lo.run_dir = dir + "/run";
  // Its own domain whatever the scenario says: concurrent points must never meet on the bus.
  lo.domain = static_cast<std::uint32_t>(transport::test_domain_id());
  lo.progress = false;
  lo.print = [&log](const std::string& line) { log << line << std::endl; };
  lo.stop_requested = stop_requested;
  try {
    const LaunchResult result = launch(scenario, lo);
    if (stop_requested && stop_requested()) {
      log << "stopped: no result\n";
      return 1;
    }
    const json summary = read_json_file(result.summary_path);
    const bool success = summary.is_object() && summary.value("success", false);
    r.status = success ? "ok" : "failed";
    if (!success) {
      r.error = summary.is_object() && summary.contains("failure") && summary["failure"].is_string()
                    ? summary["failure"].get<std::string>()
                    : result.failure;
      if (r.error.empty()) r.error = summary.is_object() ? "the run says success: false" : "no summary.json";
    }
  } catch (const std::exception& e) {
    r.status = "error";
    r.error = e.what();
  }
  r.wall_time_s = seconds_since(started);
  log << "point " << id << ": " << r.status << (r.error.empty() ? "" : ": " + r.error) << "\n";
  write_record(dir, r);
  return 0;
}

std::vector<std::size_t> points_to_run(const Sweep& sweep, const std::string& output_dir, bool rerun_failed) {
  const std::string digest = scenario_digest(sweep.scenario);
  std::vector<std::size_t> todo;
  for (const SweepPoint& p : sweep_points(sweep)) {
    const std::string dir = point_dir(output_dir, p.id);
    bool done = point_done(dir, p, digest);
    if (done && rerun_failed) {
      const auto r = point_record_from_json(read_json_file(dir + "/point.json"));
      done = r && r->status == "ok";
    }
    if (!done) todo.push_back(p.id);
  }
  return todo;
}

SweepOutcome gather_sweep(const Sweep& sweep, const std::string& output_dir) {
  SweepOutcome o;
  o.points = point_count(sweep);
  o.csv_path = (fs::path(output_dir) / "sweep.csv").string();
  const std::string csv = sweep_csv(sweep, output_dir);
  {
    std::ofstream out(o.csv_path + ".tmp");
    out << csv;
  }
  fs::rename(o.csv_path + ".tmp", o.csv_path);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // header
  const std::string digest = scenario_digest(sweep.scenario);
  for (const SweepPoint& p : sweep_points(sweep)) {
    const auto r = point_record_from_json(read_json_file(point_dir(output_dir, p.id) + "/point.json"));
    const bool current = r && r->overrides == p.overrides && r->digest == digest;
    const std::string status = current ? r->status : "missing";
    if (status == "ok")
      ++o.ok;
    else if (status == "failed")
      ++o.failed;
    else if (status == "refused")
      ++o.refused;
    else if (status == "error")
      ++o.error;
    else
      ++o.missing;
  }
  return o;
}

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
    if (!stopping && stop(o)) {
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
  if (o.wait) args.insert(args.begin(), "--wait");
  if (!sweep.slurm.partition.empty()) args.push_back("--partition=" + sweep.slurm.partition);
  if (!sweep.slurm.time.empty()) args.push_back("--time=" + sweep.slurm.time);
  args.insert(args.end(), sweep.slurm.options.begin(), sweep.slurm.options.end());
  args.push_back(script);
  print("sweep " + sweep.name + ": " + std::to_string(n) + " points, " + std::to_string(n - todo.size()) +
        " done already; submitting " + std::to_string(todo.size()) + " as a Slurm array (" + script + ")");
  ChildProcess sbatch(find_program("sbatch"), args);
  std::string job, last;
  auto last_report = Clock::now();
  bool cancelled = false;
  std::optional<ExitStatus> exit;
  while (!(exit = sbatch.poll_exit()) || sbatch.output_fd() >= 0) {
    pollfd fd{sbatch.output_fd(), POLLIN, 0};
    if (fd.fd >= 0)
      ::poll(&fd, 1, 200);
    else
      ::usleep(100000);
    for (const std::string& line : sbatch.read_lines()) {
      if (job.empty() && !line.empty() && std::isdigit(static_cast<unsigned char>(line[0]))) {
        job = line.substr(0, line.find(';'));
        print("sweep: Slurm job " + job + " submitted");
      } else if (!line.empty()) {
        last = line;
        print("sbatch: " + line);
      }
    }
    if (!cancelled && stop(o) && !job.empty()) {
      cancelled = true;
      print("sweep: cancelling Slurm job " + job);
      ChildProcess scancel(find_program("scancel"), {job});
      while (scancel.running()) ::usleep(50000);
    }
    if (o.wait && seconds_since(last_report) > 5.0) {
      last_report = Clock::now();
      std::size_t done = 0;
      for (const std::size_t id : todo) done += fs::exists(point_dir(o.output_dir, id) + "/point.json");
      print("sweep: Slurm job " + job + ": " + std::to_string(done) + "/" + std::to_string(todo.size()) +
            " points done");
    }
  }
  if (job.empty())
    throw std::runtime_error("sbatch refused the array: " + (last.empty() ? exit->describe() : last));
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
