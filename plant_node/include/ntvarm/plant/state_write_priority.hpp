// Realtime: the SCHED_FIFO priority the stepping thread writes the state at (PlantOptions::
// state_write_priority). Below the wire's and the controller's, each of the state's receivers preempts the
// write as soon as its own copy is sent, so the command comes back before the observers' copies go out. The
// thread is back at the node's priority as soon as the command answering the state is in (the receive thread
// calls command_answered: the observers' copies then go out at once) or, failing that, when the write
// returns. Only the stepping thread changes; DDS's threads, which take the commands, keep the node's
// priority.
#pragma once

#include <pthread.h>

#include <atomic>
#include <string>

namespace ntvarm::plant {

class StateWritePriority {
 public:
  /// node_priority: the SCHED_FIFO priority the node was granted (0: time-shared); requested: the one asked
  /// for the writes (0: the node's).
  StateWritePriority(int node_priority, int requested, std::string node_name);

  /// On the stepping thread, before the loop: remembers the thread and checks that it may change its
  /// priority (if not, the state is written at the node's priority and the log says why).
  void bind_to_calling_thread();
  /// Runs `write` (the state's write) at the write priority.
  template <class Write>
  void write(Write&& write) {
    if (effective_ == node_priority_) {
      write();
      return;
    }
    lower();
    write();
    restore();
  }
  /// From the receive thread: the command answering the current state is in.
  void command_answered();
  /// The priority the state is written at.
  int effective() const { return effective_; }

 private:
  void lower();
  void restore();

  int node_priority_, requested_, effective_;
  std::string node_name_;
  pthread_t stepping_thread_{};
  std::atomic<bool> lowered_{false};  // the stepping thread is at effective_
};

}  // namespace ntvarm::plant
