#include "ntvarm/plant/plant.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "ntvarm/node/observers.hpp"
#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/node/peer_matches.hpp"
#include "ntvarm/node/publish_or_count.hpp"
#include "ntvarm/node/saturating_seconds.hpp"

namespace ntvarm::plant {

namespace tp = ntvarm::transport;

namespace {

// Samples taken per call of a control or event reader; a full batch is followed by another take.
constexpr std::size_t kTakeBatch = 8;

std::chrono::nanoseconds to_ns(double seconds) { return node::seconds_to_ns(seconds); }

}  // namespace

Plant::Plant(const PlantOptions& o, const RealtimeGrant& grant)
    : o_(o),
      grant_(grant),
      events_(o.events, o.model.dof(), o.node_name),
      arm_(o.model, o.dt),
      hold_(o.model, o.hold_mode, o.hold_damping),
      bus_(o),
      intake_(o, bus_.participant, bus_.command_topic.name()),
      sources_(bus_.participant, o.participant.run_id, o.source, o.command_writers, o.command_relays),
      state_(o.robot_id, static_cast<Eigen::Index>(o.model.dof()), o.events.noise),
      hold_supervisor_(o.hold_after, o.node_name),
      log_(o.log_path, static_cast<Eigen::Index>(o.model.dof())),
      schedule_(to_ns(o.dt)),
      write_priority_(grant.fifo_priority, o.state_write_priority, o.node_name) {
  const auto n = static_cast<Eigen::Index>(o.model.dof());
  const Eigen::VectorXd q0 = o.q0.size() ? o.q0 : Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd qd0 = o.qd0.size() ? o.qd0 : Eigen::VectorXd::Zero(n);
  arm_.set_state(q0, qd0);
  tau_ = hold_.torque(q0, qd0);  // until the first command: hold where we are
  steps_ = static_cast<std::uint64_t>(std::llround(o.duration / o.dt));
  arm_.read_state(truth_);
  disturbance_ = Eigen::VectorXd::Zero(n);
  applied_tau_ = Eigen::VectorXd::Zero(n);
}

PlantSummary Plant::run(const StopFlag& stop) {
  bus_.node_status.publish(msg::NodeState{ntvarm_msg_NODE_STARTING}, step_, "waiting for its peers",
                           failed_writes_);
  wait_for_peers(stop);
  wait_for_observers(stop);
  bus_.node_status.publish(msg::NodeState{ntvarm_msg_NODE_READY}, step_, "peers matched", failed_writes_);
  intake_.rogues().watch();
  bus_.node_status.publish(msg::NodeState{ntvarm_msg_NODE_RUNNING}, step_, "running", failed_writes_);
  spdlog::info("{}: {} mode, dt = {} s, {} steps", o_.node_name,
               o_.mode == ClockMode::lockstep ? "lockstep" : "realtime", o_.dt, steps_);
  const auto started = Clock::now();
  if (o_.mode == ClockMode::lockstep) {
    run_lockstep(stop);
  } else {
    run_realtime(stop);
  }
  log_.write_staged();
  wall_time_s_ = std::chrono::duration<double>(Clock::now() - started).count();
  intake_.rogues().watch(true);
  publish_status();
  bus_.node_status.publish(msg::NodeState{ntvarm_msg_NODE_FINISHED}, step_, "finished", failed_writes_);
  bus_.state_writer.wait_for_acknowledgments(std::chrono::seconds(2));
  return summary();
}

// Before step 0: every named peer says READY in this run (by its NodeStatus), then this side's endpoints
// matched theirs: the state writer their readers (a sample is kept for a reader only once the writer matched
// it), the command reader their writers. Each peer checks its own side the same way before it says READY or
// writes, so nothing needs a settle delay. On timeout the run starts anyway, in the safe hold, naming who
// was missing. The peers are always named (check_loop_peers): a count of matched endpoints, which any
// observer satisfies, is never taken for them.
void Plant::wait_for_peers(const StopFlag& stop) {
  const auto until = Clock::now() + to_ns(o_.start_timeout);
  const auto stopping = [&] { return stop.requested() || stop_requested_; };
  {
    node::PeerDirectory directory(bus_.participant);
    const std::string& run = o_.participant.run_id;
    auto next_note = Clock::now() + std::chrono::seconds(2);
    const bool all_ready = directory.wait(
        [&] {
          if (stopping()) return true;
          const auto missing = directory.not_ready(o_.peers, run);
          if (!missing.empty() && Clock::now() >= next_note) {
            spdlog::info("{}: waiting for '{}' to be ready", o_.node_name, missing.front());
            next_note = Clock::now() + std::chrono::seconds(2);
          }
          return missing.empty();
        },
        until - Clock::now());
    if (!all_ready) {
      spdlog::warn("{}: '{}' not ready after {} s; starting anyway (safe hold)", o_.node_name,
                   directory.not_ready(o_.peers, run).front(), o_.start_timeout);
      return;
    }
  }
  node::PeerMatches matches(bus_.participant);
  matches.need(bus_.state_writer, o_.state_readers);
  matches.need(bus_.command_reader, o_.command_writers);
  const auto left = std::max(Clock::duration::zero(), until - Clock::now());
  const std::vector<std::string> missing = matches.wait(o_.node_name, left, stopping);
  if (!missing.empty() && !stopping()) {
    spdlog::warn("{}: no match with {} after {} s; starting anyway (safe hold)", o_.node_name,
                 missing.front(), o_.start_timeout);
    return;
  }
  controllers_seen_ = true;
}

// The named observers (the run's recorder) get everything from READY on, by identity: the loop does not
// start without them, since the recording would then be silently incomplete.
void Plant::wait_for_observers(const StopFlag& stop) {
  node::wait_for_observers(
      bus_.participant, {&bus_.state_writer, &bus_.status_writer, &bus_.node_status.writer()},
      node::parse_observers(o_.observers), o_.node_name, node::observer_wait(o_.start_timeout, false),
      [&] { return stop.requested() || stop_requested_; },
      {[this](const std::string& why) {
         bus_.node_status.publish(msg::NodeState{ntvarm_msg_NODE_FAILED}, step_, why, failed_writes_);
       },
       bus_.node_status.writer()});
}

// Returns whether the state went out (see write_state).
bool Plant::publish_state() {
  prepare_state();
  return write_state();
}

void Plant::prepare_state() {
  arm_.read_state(truth_);
  state_.prepare(truth_, step_, static_cast<double>(step_) * o_.dt, hold_supervisor_.active());
}

// The plant must outlive any peer: a write a lagging or dead reader blocks is counted, and the run goes on
// (see publish_or_count).
bool Plant::write_state() {
  const bool written = publish_or_count(bus_.state_writer, state_.sample(), o_.node_name, failed_writes_);
  // The last step's log line, after the state that starts the next hop of the loop.
  log_.write_staged();
  return written;
}

void Plant::publish_status() {
  tp::Sample<msg::PlantStatus> s;
  s->robot_id = o_.robot_id;
  s->step = step_;
  s->sim_time = static_cast<double>(step_) * o_.dt;
  s->mode = o_.mode == ClockMode::lockstep ? ntvarm_msg_LOCKSTEP : ntvarm_msg_REALTIME;
  s->hold_active = hold_supervisor_.active();
  s->commands_applied = intake_.applied();
  s->rejected_bad_size = intake_.rejected(Verdict::bad_size);
  s->rejected_not_finite = intake_.rejected(Verdict::not_finite);
  s->rejected_out_of_limits = intake_.rejected(Verdict::out_of_limits);
  s->rejected_wrong_source = intake_.rejected(Verdict::wrong_source);
  s->rejected_wrong_step = intake_.rejected(Verdict::wrong_step);
  s->late_commands = intake_.late();
  s->deadline_misses = schedule_.deadline_misses();
  s->rogue_writers = intake_.rogues().rogue_writers();
  s->rogue_commands = intake_.rogues().rogue_commands();
  s->paused = paused_;
  s->last_request_id = last_request_id_;
  publish_or_count(bus_.status_writer, s, o_.node_name, failed_writes_);
}

CommandIntake::Taken Plant::take_commands(bool exact_step) {
  return intake_.take(bus_.command_reader, step_, exact_step, state_.wall_time_ns(), tau_);
}

// Blocks until a command, a control request or a plant event is waiting, or until `until`; takes what came.
// Control requests and events are taken at once (they only set flags or queue changes for a step boundary),
// so their readers never keep the waitset triggered.
CommandIntake::Taken Plant::wait_and_take(Clock::time_point until, bool exact_step) {
  CommandIntake::Taken taken;
  for (const std::int64_t token : bus_.waitset.wait(until - Clock::now())) {
    if (token == PlantBus::kCommandToken) {
      taken |= take_commands(exact_step);
    } else if (token == PlantBus::kControlToken) {
      take_control();
    } else if (token == PlantBus::kEventToken) {
      take_events();
    }
  }
  return taken;
}

// Requesters re-send until they see their id answered in PlantStatus: the first copy of an id acts, every
// copy is answered (a late copy of an old PAUSE must not pause the run again after a RESUME).
void Plant::take_control() {
  bool answer = false;
  const auto handle = [&](const msg::SimControl& c, const tp::SampleInfo&) {
    if (c.robot_id != o_.robot_id) return;
    answer = answer || c.request_id != 0;
    if (c.request_id != 0) last_request_id_ = c.request_id;
    if (!sim_requests_.first_time(c.request_id)) {
      sim_requests_.count_repeat();
      return;
    }
    if (c.request_id != 0) ++distinct_sim_requests_;
    if (c.command == ntvarm_msg_SIM_STOP) stop_requested_ = true;
    if (c.command == ntvarm_msg_SIM_PAUSE) paused_ = true;
    if (c.command == ntvarm_msg_SIM_RESUME) paused_ = false;
    sim_requests_.decide(c.request_id, true);
  };
  while (bus_.control_reader.take_each(handle, kTakeBatch) == kTakeBatch) {
  }
  if (answer) publish_status();
}

void Plant::take_events() {
  const auto handle = [&](const msg::PlantEvent& e, const tp::SampleInfo&) {
    if (e.robot_id != o_.robot_id) return;
    events_.receive(e, state_.noise());
  };
  while (bus_.event_reader.take_each(handle, kTakeBatch) == kTakeBatch) {
  }
}

// At a step boundary: no step is taken while a SIM_PAUSE holds (until SIM_RESUME, SIM_STOP or a signal).
void Plant::wait_while_paused(const StopFlag& stop) {
  while (paused_ && !stop_requested_ && !stop.requested()) {
    bus_.pause_waitset.wait(std::chrono::milliseconds(50));
    take_control();
  }
}

void Plant::missed_period() {
  if (hold_supervisor_.period_missed(step_) == HoldSupervisor::Change::engaged) publish_status();
  if (hold_supervisor_.active()) {
    arm_.read_state(truth_);
    tau_ = hold_.torque(truth_.q, truth_.qd);
  }
}

void Plant::command_arrived() {
  if (hold_supervisor_.command_arrived(step_) == HoldSupervisor::Change::released) publish_status();
}

// The Bullet step: the torque applied over this step is logged with the state published for it, then the arm
// moves on by dt.
void Plant::advance() {
  const double t = static_cast<double>(step_) * o_.dt;
  events_.applied_torque(t, tau_, disturbance_, applied_tau_);
  if (log_.enabled()) {
    arm_.read_state(truth_);
    log_.stage(step_, t, state_.q(), state_.qd(), truth_.q, truth_.qd, applied_tau_,
               hold_supervisor_.active());
  }
  arm_.step(applied_tau_);
  ++step_;
  // A diverged simulation stops the run at once: nothing after a non-finite state is a simulation.
  arm_.read_state(truth_);
  if (!diverged_at_step_ && (!truth_.q.allFinite() || !truth_.qd.allFinite())) {
    diverged_at_step_ = step_;
    stop_requested_ = true;
    spdlog::error("{}: the simulated state is not finite after step {}: the run stops", o_.node_name, step_);
  }
  if (o_.status_every > 0 && step_ % static_cast<std::uint64_t>(o_.status_every) == 0) {
    intake_.rogues().watch();
    publish_status();
  }
}

PlantSummary Plant::summary() const {
  PlantSummary s;
  s.steps = step_;
  s.diverged_at_step = diverged_at_step_;
  s.wall_time_s = wall_time_s_;
  s.commands_applied = intake_.applied();
  for (int i = 1; i < 6; ++i) s.rejected[i] = intake_.rejected(static_cast<Verdict>(i));
  s.late_commands = intake_.late();
  s.missed_periods = hold_supervisor_.missed_periods();
  s.deadline_misses = schedule_.deadline_misses();
  s.hold_engagements = hold_supervisor_.engagements();
  s.saturated_commands = intake_.saturated();
  s.failed_writes = failed_writes_;
  s.latency_p50_us = intake_.latencies_us().percentile(0.5);
  s.latency_p99_us = intake_.latencies_us().percentile(0.99);
  s.latency_max_us = intake_.latencies_us().max();
  s.state_lateness_p50_us = schedule_.lateness_us().percentile(0.5);
  s.state_lateness_p99_us = schedule_.lateness_us().percentile(0.99);
  s.state_lateness_max_us = schedule_.lateness_us().max();
  s.fifo_priority = grant_.fifo_priority;
  s.state_write_priority = write_priority_.effective();
  s.receive_thread_commands = receive_thread_commands_;
  s.answers_after_period_end = answers_after_period_end_;
  s.memory_locked = grant_.memory_locked;
  s.cpu = grant_.cpu;
  s.start_resends = start_resends_;
  s.sim_requests = distinct_sim_requests_;
  s.repeated_sim_requests = sim_requests_.repeats();
  s.step_pauses = step_pauses_;
  s.rejoin_timeouts = rejoin_timeouts_;
  s.long_waits = long_waits_;
  s.longest_wait_s = longest_wait_s_;
  s.lockstep_failure = lockstep_failure_;
  s.rogue_writers = intake_.rogues().rogue_writers();
  s.rogue_commands = intake_.rogues().rogue_commands();
  const sim::JointState st = arm_.state();
  s.final_q = st.q;
  s.final_qd = st.qd;
  s.hold_episodes = hold_supervisor_.episodes();
  s.deadline_miss_windows = schedule_.deadline_miss_windows();
  s.missed_period_windows = schedule_.missed_period_windows();
  s.published.add(bus_.state_writer).add(bus_.status_writer).add(bus_.node_status.writer());
  return s;
}

}  // namespace ntvarm::plant
