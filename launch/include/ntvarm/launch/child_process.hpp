// A child process whose stdout and stderr arrive, line by line, through one pipe the launcher polls.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace ntvarm::launch {

// How a process ended.
struct ExitStatus {
  int code = 0;    // exit code when it exited
  int signal = 0;  // the signal that killed it, 0 when it exited
  bool success() const { return signal == 0 && code == 0; }
  std::string describe() const;  // "exit status 3", "killed by signal 9 (SIGKILL)"
};

class ChildProcess {
 public:
  /// Starts `program` with `args`; throws std::runtime_error when it cannot be started. The child gets its
  /// own process group, so a Ctrl-C at the terminal reaches only the launcher, which stops the children in
  /// order. `cpus` (empty: the launcher's) is the CPU affinity it starts with; a CPU this process may not
  /// use is an error. `nice` (0..19) is added to the launcher's nice value for the child.
  ChildProcess(const std::string& program, const std::vector<std::string>& args,
               const std::vector<std::string>& extra_env = {}, const std::vector<int>& cpus = {},
               int nice = 0);
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  /// Kills (SIGKILL) and reaps a child still running: a launcher that fails never leaves a node behind.
  ~ChildProcess();

  pid_t pid() const noexcept { return pid_; }
  /// The read end of the output pipe (non-blocking), -1 once it reached end of file.
  int output_fd() const noexcept { return fd_; }
  /// Reads what is available; returns the complete lines (without '\n'). At end of file the last partial
  /// line is returned too and output_fd() becomes -1.
  std::vector<std::string> read_lines();

  /// Reaps the child if it ended (non-blocking).
  std::optional<ExitStatus> poll_exit();
  bool running() { return !poll_exit().has_value(); }
  void send(int signal);

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string partial_;
  std::optional<ExitStatus> exit_;
};

}  // namespace ntvarm::launch
