// The plant node's loop: steps the Bullet arm once per period with the torque of the latest accepted command
// (or the safe hold's) and publishes the state. plant.cpp holds what both clock modes share (start, the step,
// the state and status writes, control requests and events), lockstep_loop.cpp and realtime_loop.cpp the two
// loops. Everything is built once; the per-step path reuses its buffers and allocates nothing.
#pragma once

#include <pthread.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdint>

#include "ntvarm/node/priority_inheritance_mutex.hpp"
#include "ntvarm/node/realtime_setup.hpp"
#include "ntvarm/node/request_ledger.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/plant/command_intake.hpp"
#include "ntvarm/plant/command_source_watch.hpp"
#include "ntvarm/plant/event_schedule.hpp"
#include "ntvarm/plant/hold_supervisor.hpp"
#include "ntvarm/plant/measured_state.hpp"
#include "ntvarm/plant/plant_bus.hpp"
#include "ntvarm/plant/plant_log.hpp"
#include "ntvarm/plant/plant_node.hpp"
#include "ntvarm/plant/realtime_schedule.hpp"
#include "ntvarm/plant/safe_hold.hpp"
#include "ntvarm/plant/state_write_priority.hpp"
#include "ntvarm/sim/bullet_arm.hpp"

namespace ntvarm::plant {

class Plant {
 public:
  /// `grant`: what enter_realtime obtained (realtime mode), before the participant was made.
  Plant(const PlantOptions& o, const RealtimeGrant& grant);

  /// Runs until the duration is over, a SIM_STOP arrives or `stop` is requested.
  PlantSummary run(const StopFlag& stop);

 private:
  using Clock = std::chrono::steady_clock;

  // plant.cpp
  void wait_for_peers(const StopFlag& stop);
  void wait_for_observers(const StopFlag& stop);
  bool publish_state();  // prepare_state and write_state
  void prepare_state();
  bool write_state();
  void publish_status();
  CommandIntake::Taken take_commands(bool exact_step);
  CommandIntake::Taken wait_and_take(Clock::time_point until, bool exact_step);
  void take_control();
  void take_events();
  void wait_while_paused(const StopFlag& stop);
  void missed_period();
  void command_arrived();
  void advance();
  PlantSummary summary() const;

  // lockstep_loop.cpp
  bool await_command(const StopFlag& stop, bool written);
  bool resend_first_state(const StopFlag& stop);
  void run_lockstep(const StopFlag& stop);
  void finish_step(bool got);
  void run_lockstep_steps(const StopFlag& stop);
  void lockstep_command_in_receive_thread();
  bool take_current_command();
  void await_from(Clock::time_point written);

  // lockstep_wait.cpp
  enum class Overdue { answered, wait, missed, failed };
  Overdue judge_overdue_step();
  void fail_lockstep(const std::string& why);

  // step_pause.cpp
  bool pause_due();  // a configured pause comes before step_ (not taken yet)
  void take_pause(const StopFlag& stop);
  void pause_before_step(const StepPause& pause, const StopFlag& stop);

  // realtime_loop.cpp
  void take_commands_in_receive_thread();
  void run_realtime(const StopFlag& stop);

  const PlantOptions& o_;
  RealtimeGrant grant_;
  // What the receive thread (taking commands) and the stepping thread share. Declared before the
  // readers, so that it outlives a listener call in progress when they go.
  PriorityInheritanceMutex command_mutex_;
  EventSchedule events_;
  sim::BulletArm arm_;
  SafeHold hold_;
  PlantBus bus_;
  CommandIntake intake_;
  CommandSourceWatch sources_;
  MeasuredState state_;
  HoldSupervisor hold_supervisor_;
  PlantLog log_;
  RealtimeSchedule schedule_;
  StateWritePriority write_priority_;

  // Per-step buffers.
  sim::JointState truth_;
  Eigen::VectorXd tau_;  // the latest accepted command, or the hold's torque
  Eigen::VectorXd disturbance_, applied_tau_;

  std::uint64_t steps_ = 0, step_ = 0;
  std::uint64_t failed_writes_ = 0;  // states and statuses a writer could not write
  std::uint64_t start_resends_ = 0;
  std::uint64_t step_pauses_ = 0, rejoin_timeouts_ = 0;  // lockstep: configured pauses taken; rejoins missed
  std::size_t next_pause_ = 0;                           // into o_.pauses
  double wall_time_s_ = 0.0;
  bool controllers_seen_ = false;  // the peers were there (and matched) before step 0
  bool refused_current_ = false;
  std::optional<std::uint64_t>
      diverged_at_step_;  // lockstep: the selected source's answer to this step was refused
  bool stop_requested_ = false, paused_ = false;
  node::RequestLedger<bool> sim_requests_;  // SimControl request ids acted on
  std::uint64_t distinct_sim_requests_ = 0, last_request_id_ = 0;
  // Realtime: a valid command was accepted by the receive thread in the current period, and one answering
  // the current step; commands it accepted in all; periods that ended before their own command was taken.
  bool received_ = false, answered_current_ = false;
  std::uint64_t receive_thread_commands_ = 0, answers_after_period_end_ = 0;
  // Lockstep from step 1 on: the receive thread finishes the awaited step when its command comes (else the
  // stepping thread has the step), by command_deadline_ (the lockstep timeout); the state of a step the
  // receive thread started could not be written (the stepping thread retries); the run's stop flag.
  bool receive_steps_ = false, state_write_failed_ = false;
  Clock::time_point command_deadline_{};
  // Lockstep: when the awaited step's state went out; the steps waited for past lockstep_timeout, the
  // longest wait, the next progress message; why the run failed (see PlantSummary).
  Clock::time_point awaited_since_{}, next_wait_note_{};
  std::uint64_t long_waits_ = 0, long_wait_step_ = ~std::uint64_t{0};
  double longest_wait_s_ = 0.0;
  std::string lockstep_failure_, gone_reported_;
  const StopFlag* stop_ = nullptr;
};

}  // namespace ntvarm::plant
