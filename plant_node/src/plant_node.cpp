#include "ntvarm/plant/plant_node.hpp"

#include <spdlog/spdlog.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "ntvarm/node/latency_histogram.hpp"
#include "ntvarm/node/priority_inheritance_mutex.hpp"
#include "ntvarm/node/publish_or_count.hpp"
#include "ntvarm/node/realtime_setup.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/node/summary_file.hpp"
#include "ntvarm/node/wall_clock.hpp"
#include "ntvarm/plant/command_gate.hpp"
#include "ntvarm/plant/measurement_noise.hpp"
#include "ntvarm/sim/bullet_arm.hpp"
#include "ntvarm/transport/participant_monitor.hpp"
#include "ntvarm/transport/publication_monitor.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::plant {

namespace tp = ntvarm::transport;
using Clock = std::chrono::steady_clock;

ClockMode parse_clock_mode(const std::string& name) {
  if (name == "lockstep") return ClockMode::lockstep;
  if (name == "realtime") return ClockMode::realtime;
  throw std::invalid_argument("unknown plant mode '" + name + "' (lockstep, realtime)");
}

namespace {

std::string json_vector(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os.precision(17);
  os << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v(i);
  os << "]";
  return os.str();
}

// Appends CSV cells to a line buffer with the precision the log always had (printf "%.12g"), without the
// locale and stream machinery of operator<< on the per-step path.
class CsvLine {
 public:
  void clear() { text_.clear(); }
  void cell(std::uint64_t v) {
    comma();
    char buf[24];
    text_.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  }
  void cell(double v) {
    comma();
    char buf[32];
    text_.append(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 12).ptr);
  }
  void end_line() { text_.push_back('\n'); }
  const std::string& text() const { return text_; }

 private:
  void comma() {
    if (!text_.empty()) text_.push_back(',');
  }
  std::string text_;
};

// Sleeps until an absolute time on the steady clock (CLOCK_MONOTONIC in libstdc++): no drift from computing a
// relative interval, and a signal does not shorten it.
void sleep_until(Clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// Everything the loop needs, built once; the per-step path reuses its buffers and allocates nothing.
class Plant {
 public:
  Plant(const PlantOptions& o, const RealtimeGrant& grant)
      : o_(o),
        grant_(grant),
        arm_(o.model, o.dt),
        gate_(gate_config(o)),
        hold_(o.model, o.hold_mode, o.hold_damping),
        noise_(o.events.noise),
        participant_(tp::node_participant(o.domain_id, o.loopback, o.topic_remap, o.participant)),
        publications_(participant_),
        participants_(participant_),
        state_topic_(participant_),
        command_topic_(participant_),
        status_topic_(participant_),
        event_topic_(participant_),
        control_topic_(participant_),
        node_topic_(participant_),
        state_writer_(participant_, state_topic_, tp::QosProfile::keep_all()),
        command_reader_(participant_, command_topic_, tp::QosProfile::keep_all()),
        status_writer_(participant_, status_topic_, tp::QosProfile::latched()),
        event_reader_(participant_, event_topic_, tp::QosProfile::keep_all()),
        control_reader_(participant_, control_topic_, tp::QosProfile::keep_all()),
        node_writer_(participant_, node_topic_, tp::QosProfile::latched()),
        waitset_(participant_),
        pause_waitset_(participant_) {
    o.events.validate(o.model.dof());
    const auto n = static_cast<Eigen::Index>(o.model.dof());
    const Eigen::VectorXd q0 = o.q0.size() ? o.q0 : Eigen::VectorXd::Zero(n);
    const Eigen::VectorXd qd0 = o.qd0.size() ? o.qd0 : Eigen::VectorXd::Zero(n);
    arm_.set_state(q0, qd0);
    tau_ = hold_.torque(q0, qd0);  // until the first command: hold where we are
    // One waitset for everything the loop reacts to, so a step blocks once and learns in the same call
    // whether a command, a control request or a plant event came in: nothing is polled per step.
    waitset_.attach(command_reader_, kCommandToken);
    waitset_.attach(control_reader_, kControlToken);
    waitset_.attach(event_reader_, kEventToken);
    // While paused only control requests matter; a pending command must not make the pause spin.
    pause_waitset_.attach(control_reader_, kControlToken);
    steps_ = static_cast<std::uint64_t>(std::llround(o.duration / o.dt));
    // Buffers of the per-step path, sized once.
    arm_.read_state(truth_);
    measured_q_ = truth_.q;
    measured_qd_ = truth_.qd;
    saturated_ = Eigen::VectorXd::Zero(n);
    disturbance_ = Eigen::VectorXd::Zero(n);
    applied_tau_ = Eigen::VectorXd::Zero(n);
    for (auto* seq : {&state_msg_->q, &state_msg_->qd, &state_msg_->q_true, &state_msg_->qd_true}) {
      tp::assign_joints(*seq, Eigen::VectorXd::Zero(n), "state");
    }
    if (!o.log_path.empty()) {
      log_.open(o.log_path);
      if (!log_) throw std::invalid_argument("cannot write the plant log " + o.log_path);
      log_ << "step,t";
      for (const char* f : {"q", "qd", "q_true", "qd_true", "tau"}) {
        for (Eigen::Index i = 0; i < n; ++i) log_ << "," << f << i + 1;
      }
      log_ << ",hold\n";
      log_.precision(12);
    }
    pending_payloads_ = o.events.payload_changes;
    std::sort(pending_payloads_.begin(), pending_payloads_.end(),
              [](const PayloadChange& a, const PayloadChange& b) { return a.time < b.time; });
  }

  PlantSummary run(const StopFlag& stop) {
    publish_node(msg::NodeState{ntvarm_msg_NODE_READY}, "waiting for a controller");
    if (!command_reader_.wait_for_writers(std::max(1, o_.expect_controllers), to_ns(o_.start_timeout))) {
      spdlog::warn("{}: fewer than {} command writers after {} s; starting anyway (safe hold)", o_.node_name,
                   std::max(1, o_.expect_controllers), o_.start_timeout);
    } else {
      controllers_seen_ = true;
      // Discovery is per endpoint: a controller whose command writer we see may not see our state writer yet,
      // and would miss state 0. Every command writer belongs to a process that also reads the state, so wait
      // until there are at least as many state readers as command writers.
      const auto until = Clock::now() + to_ns(o_.start_timeout);
      while (state_writer_.matched_readers() < command_reader_.matched_writers() && Clock::now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      // Matching is seen first on one side: a reader we already count may not know our writer yet and would
      // drop state 0. A short settle lets the other side finish (a launcher gating on NodeStatus is the real
      // fix).
      std::this_thread::sleep_for(to_ns(o_.start_settle));
    }
    watch_command_writers();
    publish_node(msg::NodeState{ntvarm_msg_NODE_RUNNING}, "running");
    spdlog::info("{}: {} mode, dt = {} s, {} steps", o_.node_name,
                 o_.mode == ClockMode::lockstep ? "lockstep" : "realtime", o_.dt, steps_);
    const auto started = Clock::now();
    if (o_.mode == ClockMode::lockstep) {
      run_lockstep(stop);
    } else {
      run_realtime(stop);
    }
    wall_time_s_ = std::chrono::duration<double>(Clock::now() - started).count();
    watch_command_writers(true);
    publish_status();
    publish_node(msg::NodeState{ntvarm_msg_NODE_FINISHED}, "finished");
    state_writer_.wait_for_acknowledgments(std::chrono::seconds(2));
    return summary();
  }

 private:
  static constexpr std::int64_t kCommandToken = 1;
  static constexpr std::int64_t kControlToken = 2;
  static constexpr std::int64_t kEventToken = 3;
  // Samples taken per call: a step normally brings one command (two with a misbehaving peer); a full batch
  // is followed by another take, so nothing is left behind.
  static constexpr std::size_t kTakeBatch = 8;

  static CommandGateConfig gate_config(const PlantOptions& o) {
    CommandGateConfig c;
    const auto n = static_cast<Eigen::Index>(o.model.dof());
    c.torque_limit = Eigen::VectorXd(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double model_limit = o.model.links[static_cast<std::size_t>(i)].limits.effort;
      c.torque_limit(i) = o.torque_limit.size() == n                      ? o.torque_limit(i)
                          : o.torque_limit.size() == 1                    ? o.torque_limit(0)
                          : std::isfinite(model_limit) && model_limit > 0 ? model_limit
                                                                          : 1e4;
    }
    c.selected_source = o.source;
    return c;
  }

  static std::chrono::nanoseconds to_ns(double seconds) {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(seconds * 1e9));
  }

  void publish_node(msg::NodeState state, const std::string& detail) {
    tp::Sample<msg::NodeStatus> s;
    tp::assign_string(s->node, o_.node_name, "node");
    tp::assign_string(s->role, "plant", "role");
    s->robot_id = o_.robot_id;
    s->state = state;
    s->step = step_;
    tp::assign_string(s->detail, detail.substr(0, 120), "detail");
    node_writer_.write(s);
  }

  // Returns whether the state went out (see write_state).
  bool publish_state() {
    prepare_state();
    return write_state();
  }

  void prepare_state() {
    arm_.read_state(truth_);
    measured_q_ = truth_.q;
    measured_qd_ = truth_.qd;
    noise_.apply(measured_q_, measured_qd_);
    msg::JointState& s = *state_msg_;
    s.robot_id = o_.robot_id;
    s.step = step_;
    s.sim_time = static_cast<double>(step_) * o_.dt;
    s.source_wall_time_ns = wall_time_ns();
    // Same lengths every step: assign_joints reuses the buffers (and still refuses a non-finite state).
    tp::assign_joints(s.q, measured_q_, "q");
    tp::assign_joints(s.qd, measured_qd_, "qd");
    tp::assign_joints(s.q_true, truth_.q, "q_true");
    tp::assign_joints(s.qd_true, truth_.qd, "qd_true");
    s.flags =
        (noise_.active() ? ntvarm_msg_STATE_NOISY : 0u) | (hold_active_ ? ntvarm_msg_STATE_HOLD_ACTIVE : 0u);
    last_state_wall_ns_ = s.source_wall_time_ns;
  }

  // The plant must outlive any peer: a write a lagging or dead reader blocks is counted, and the run goes on
  // (see publish_or_count).
  bool write_state() { return publish_or_count(state_writer_, state_msg_, o_.node_name, failed_writes_); }

  void publish_status() {
    tp::Sample<msg::PlantStatus> s;
    s->robot_id = o_.robot_id;
    s->step = step_;
    s->sim_time = static_cast<double>(step_) * o_.dt;
    s->mode = o_.mode == ClockMode::lockstep ? ntvarm_msg_LOCKSTEP : ntvarm_msg_REALTIME;
    s->hold_active = hold_active_;
    s->commands_applied = applied_;
    s->rejected_bad_size = rejected_[static_cast<int>(Verdict::bad_size)];
    s->rejected_not_finite = rejected_[static_cast<int>(Verdict::not_finite)];
    s->rejected_out_of_limits = rejected_[static_cast<int>(Verdict::out_of_limits)];
    s->rejected_wrong_source = rejected_[static_cast<int>(Verdict::wrong_source)];
    s->rejected_wrong_step = rejected_[static_cast<int>(Verdict::wrong_step)];
    s->late_commands = late_;
    s->deadline_misses = deadline_misses_;
    s->rogue_writers = rogue_writers_;
    s->rogue_commands = rogue_commands_;
    publish_or_count(status_writer_, s, o_.node_name, failed_writes_);
  }

  // A writer of the plant's command topic, as discovery and its commands show it.
  struct CommandWriter {
    std::uint64_t handle = 0;  // publication handle (SampleInfo::publication_handle of its samples)
    std::array<std::uint8_t, 16> participant{};
    bool discovered = false;  // seen on DCPSPublication (else only its samples were)
    bool rogue = false;       // not from an expected node: its commands are dropped
    bool reported = false;    // logged (once per writer) and counted in rogue_writers_
    std::uint64_t rogue_commands = 0;
  };

  // Whether rogue detection applies: only against a selected source is there an expected writer.
  bool detecting_rogues() const { return !o_.source.empty(); }

  std::string writer_name(const CommandWriter& w) const {
    const auto it = participant_names_.find(w.participant);
    std::string name = it == participant_names_.end() || it->second.empty()
                           ? "an unnamed participant"
                           : "participant '" + it->second + "'";
    char guid[40];
    std::snprintf(guid, sizeof guid, "%02x%02x%02x%02x:%02x%02x%02x%02x:%02x%02x%02x%02x", w.participant[0],
                  w.participant[1], w.participant[2], w.participant[3], w.participant[4], w.participant[5],
                  w.participant[6], w.participant[7], w.participant[8], w.participant[9], w.participant[10],
                  w.participant[11]);
    return name + " (" + guid + ", writer " + std::to_string(w.handle) + ")";
  }

  bool expected_node(const std::array<std::uint8_t, 16>& participant) const {
    const auto it = participant_names_.find(participant);
    if (it == participant_names_.end() || it->second.empty()) return false;
    const std::string& name = it->second;
    return name == o_.source ||
           std::find(o_.command_relays.begin(), o_.command_relays.end(), name) != o_.command_relays.end();
  }

  void report_rogue(CommandWriter& w, const std::string& why) {
    if (w.reported) return;
    w.reported = true;
    ++rogue_writers_;
    spdlog::warn("{}: rogue command writer: {} {} (selected source '{}'; {} rogue writer(s) so far)",
                 o_.node_name, writer_name(w), why, o_.source, rogue_writers_);
  }

  // Takes what discovery learnt since the last call and classifies the command topic's writers. `final`:
  // the run is over; a writer whose participant never announced itself counts as rogue.
  void watch_command_writers(bool final = false) {
    if (!detecting_rogues()) return;
    for (const tp::DiscoveredParticipant& p : participants_.take()) {
      if (p.alive && !p.node_name.empty()) participant_names_[p.guid] = p.node_name;
    }
    for (const tp::DiscoveredPublication& p : publications_.take()) {
      if (!p.alive || p.local || p.topic_name != command_topic_.name()) continue;
      CommandWriter& w = command_writer(p.publication_handle);
      w.participant = p.participant_guid;
      w.discovered = true;
    }
    for (CommandWriter& w : command_writers_) {
      if (!w.discovered) continue;
      const bool named = participant_names_.count(w.participant) != 0;
      if (expected_node(w.participant)) continue;
      if (named || final) {
        w.rogue = true;
        report_rogue(w, "writes the command topic " + command_topic_.name() + " but is not an expected node");
      }
    }
  }

  CommandWriter& command_writer(std::uint64_t handle) {
    for (CommandWriter& w : command_writers_) {
      if (w.handle == handle) return w;
    }
    command_writers_.push_back({});
    command_writers_.back().handle = handle;
    return command_writers_.back();
  }

  // Before the gate: false drops the command (a rogue writer's). A command from an expected writer but of
  // another source than the selected one is counted as rogue here and left to the gate (wrong_source).
  bool from_expected_writer(std::uint64_t handle, std::string_view source) {
    if (!detecting_rogues()) return true;
    CommandWriter* w = nullptr;
    for (CommandWriter& c : command_writers_) {
      if (c.handle == handle) w = &c;
    }
    if (w == nullptr || (!w->rogue && !expected_node(w->participant))) {
      // A writer we have a sample of is matched, so discovery knows it: take what it knows now.
      watch_command_writers();
      w = &command_writer(handle);
      if (!w->rogue && !expected_node(w->participant)) {
        w->rogue = true;
        report_rogue(*w, "sends commands but is not an expected node");
      }
    }
    if (w->rogue) {
      ++w->rogue_commands;
      ++rogue_commands_;
      return false;
    }
    if (source != o_.source) {
      ++w->rogue_commands;
      ++rogue_commands_;
      report_rogue(*w, "sends commands of source '" + std::string(source) + "'");
    }
    return true;
  }

  struct Taken {
    bool accepted = false;         // a valid command was accepted into tau_
    bool answers_current = false;  // ... and it answers the state of the current step
  };

  // Takes every command waiting. In lockstep (exact_step) only a command for the current step is accepted; in
  // realtime any step not older than the last accepted one is.
  Taken take_commands(bool exact_step) {
    Taken taken;
    const auto handle = [&](const msg::JointCommand& c, const tp::SampleInfo& info) {
      if (c.robot_id != o_.robot_id) return;  // another robot's command (keyed instances share the topic)
      const std::string_view source = tp::to_string_view(c.source);
      if (!from_expected_writer(info.publication_handle, source)) return;
      const Eigen::Map<const Eigen::VectorXd> tau = tp::view(c.tau);
      if (exact_step && c.step < step_ && (o_.source.empty() || source == o_.source)) {
        ++late_;  // answers a step we already left (after a timeout)
        return;
      }
      const Verdict v = gate_.check(source, c.step, step_, exact_step, tau, saturated_);
      if (v != Verdict::accepted) {
        if (rejected_[static_cast<int>(v)]++ == 0 || rejected_[static_cast<int>(v)] % 1000 == 0) {
          spdlog::warn("{}: rejected command for step {} from '{}': {} ({} so far)", o_.node_name, c.step,
                       source, describe(v), rejected_[static_cast<int>(v)]);
        }
        return;
      }
      if (c.source_wall_time_ns > 0 && last_state_wall_ns_ > 0 && c.step == step_) {
        latencies_us_.add(static_cast<double>(wall_time_ns() - last_state_wall_ns_) * 1e-3);
      }
      if (!exact_step && c.step + 1 < step_) ++late_;
      tau_ = saturated_;
      ++applied_;
      taken.accepted = true;
      taken.answers_current = taken.answers_current || c.step == step_;
    };
    while (command_reader_.take_each(handle, kTakeBatch) == kTakeBatch) {
    }
    return taken;
  }

  // Blocks until a command, a control request or a plant event is waiting, or until `until`; takes what came.
  // Control requests and events are taken at once (they only set flags or queue changes for a step
  // boundary), so their readers never keep the waitset triggered.
  Taken wait_and_take(Clock::time_point until, bool exact_step) {
    Taken taken;
    for (const std::int64_t token : waitset_.wait(until - Clock::now())) {
      if (token == kCommandToken) {
        const Taken t = take_commands(exact_step);
        taken.accepted = taken.accepted || t.accepted;
        taken.answers_current = taken.answers_current || t.answers_current;
      } else if (token == kControlToken) {
        take_control();
      } else if (token == kEventToken) {
        take_events();
      }
    }
    return taken;
  }

  void take_control() {
    const auto handle = [&](const msg::SimControl& c, const tp::SampleInfo&) {
      if (c.robot_id != o_.robot_id) return;
      if (c.command == ntvarm_msg_SIM_STOP) stop_requested_ = true;
      if (c.command == ntvarm_msg_SIM_PAUSE) paused_ = true;
      if (c.command == ntvarm_msg_SIM_RESUME) paused_ = false;
    };
    while (control_reader_.take_each(handle, kTakeBatch) == kTakeBatch) {
    }
  }

  void take_events() {
    const auto handle = [&](const msg::PlantEvent& e, const tp::SampleInfo&) {
      if (e.robot_id != o_.robot_id) return;
      apply_runtime_event(e);
    };
    while (event_reader_.take_each(handle, kTakeBatch) == kTakeBatch) {
    }
  }

  // At a step boundary: no step is taken while a SIM_PAUSE holds (until SIM_RESUME, SIM_STOP or a signal).
  void wait_while_paused(const StopFlag& stop) {
    while (paused_ && !stop_requested_ && !stop.requested()) {
      pause_waitset_.wait(std::chrono::milliseconds(50));
      take_control();
    }
  }

  void apply_runtime_event(const msg::PlantEvent& e) {
    const Eigen::Map<const Eigen::VectorXd> values = tp::view(e.values);
    try {
      if (e.kind == ntvarm_msg_PAYLOAD_CHANGE && values.size() >= 1) {
        pending_payloads_.push_back({e.at_time, static_cast<int>(e.link_index), values(0)});
        PlantEvents check;
        check.payload_changes = {pending_payloads_.back()};
        check.validate(o_.model.dof());
        std::sort(pending_payloads_.begin(), pending_payloads_.end(),
                  [](const PayloadChange& a, const PayloadChange& b) { return a.time < b.time; });
      } else if (e.kind == ntvarm_msg_DISTURBANCE_ON) {
        Disturbance d;
        d.start = e.at_time;
        d.amplitude = values;
        PlantEvents check;
        check.disturbances = {d};
        check.validate(o_.model.dof());
        runtime_disturbances_.push_back(d);
      } else if (e.kind == ntvarm_msg_DISTURBANCE_OFF) {
        for (auto& d : runtime_disturbances_) d.stop = std::min(d.stop, e.at_time);
      } else if (e.kind == ntvarm_msg_NOISE_CHANGE && values.size() >= 3) {
        NoiseConfig c = o_.events.noise;
        c.distribution = values(0) == 0   ? NoiseDistribution::none
                         : values(0) == 1 ? NoiseDistribution::uniform
                                          : NoiseDistribution::gaussian;
        c.position = values(1);
        c.velocity = values(2);
        noise_.reconfigure(c);
      } else {
        spdlog::warn("{}: ignored plant event {} (kind {}, {} values)", o_.node_name, e.event_id,
                     static_cast<int>(e.kind), values.size());
      }
    } catch (const std::exception& ex) {
      if (e.kind == ntvarm_msg_PAYLOAD_CHANGE) pending_payloads_.pop_back();
      spdlog::warn("{}: rejected plant event {}: {}", o_.node_name, e.event_id, ex.what());
    }
  }

  void apply_scheduled_events() {
    const double t = static_cast<double>(step_) * o_.dt;
    while (!pending_payloads_.empty() && pending_payloads_.front().time <= t + 0.5 * o_.dt) {
      const PayloadChange p = pending_payloads_.front();
      pending_payloads_.erase(pending_payloads_.begin());
      arm_.set_link_mass(static_cast<std::size_t>(p.link), p.mass);
      spdlog::info("{}: t = {:.3f} s: link {} mass -> {} kg", o_.node_name, t, p.link, p.mass);
    }
  }

  // tau_ plus the scheduled and run-time disturbances at the current step, into applied_tau_.
  void compute_applied_torque() {
    const double t = static_cast<double>(step_) * o_.dt;
    o_.events.disturbance_into(t, disturbance_);
    applied_tau_.noalias() = tau_ + disturbance_;
    for (const Disturbance& d : runtime_disturbances_) {
      if (t >= d.start && t < d.stop) applied_tau_ += d.amplitude;
    }
  }

  void missed_period() {
    ++missed_;
    ++missed_total_;
    spdlog::debug("{}: no valid command for step {} ({} in a row)", o_.node_name, step_, missed_);
    if (!hold_active_ && missed_ >= static_cast<std::uint64_t>(std::max(1, o_.hold_after))) {
      hold_active_ = true;
      ++hold_engagements_;
      episodes_.push_back({last_commanded_step_, step_, 0});
      spdlog::warn("{}: no valid command for {} periods at step {}: safe hold engaged", o_.node_name, missed_,
                   step_);
      publish_status();
    }
    if (hold_active_) {
      arm_.read_state(truth_);
      tau_ = hold_.torque(truth_.q, truth_.qd);
    }
  }

  void command_arrived() {
    missed_ = 0;
    last_commanded_step_ = step_;
    if (hold_active_) {
      hold_active_ = false;
      episodes_.back().released_step = step_;
      spdlog::info("{}: valid commands are back at step {}: safe hold released", o_.node_name, step_);
      publish_status();
    }
  }

  void advance() {
    compute_applied_torque();
    if (log_.is_open()) write_log_line();
    arm_.step(applied_tau_);
    ++step_;
    if (o_.status_every > 0 && step_ % static_cast<std::uint64_t>(o_.status_every) == 0) {
      watch_command_writers();
      publish_status();
    }
  }

  // step, t, the state published this step (measured), the truth, the applied torque, the hold flag.
  void write_log_line() {
    arm_.read_state(truth_);
    csv_.clear();
    csv_.cell(step_);
    csv_.cell(static_cast<double>(step_) * o_.dt);
    for (const Eigen::VectorXd* v : {&measured_q_, &measured_qd_, &truth_.q, &truth_.qd, &applied_tau_}) {
      for (Eigen::Index i = 0; i < v->size(); ++i) csv_.cell((*v)(i));
    }
    csv_.cell(static_cast<std::uint64_t>(hold_active_ ? 1 : 0));
    csv_.end_line();
    log_.write(csv_.text().data(), static_cast<std::streamsize>(csv_.text().size()));
  }

  // Lockstep: waits up to the lockstep timeout for the command answering the current step. A controller
  // cannot answer a state it never got, so a state write that failed is retried within the same timeout.
  bool await_command(const StopFlag& stop, bool written) {
    const auto deadline = Clock::now() + to_ns(o_.lockstep_timeout);
    while (!written && Clock::now() < deadline && !stop.requested()) written = write_state();
    if (!written) return false;
    bool got = false;
    do {
      got = wait_and_take(deadline, true).accepted;
    } while (!got && Clock::now() < deadline && !stop.requested());
    return got;
  }

  // The start of a lockstep run. A controller whose command writer we matched may not have matched our state
  // writer yet when state 0 went out; its reader (volatile) then never gets it, and the run would begin with
  // a missed period and not repeat. So state 0 is written again, the identical sample, every lockstep timeout
  // until a command answers it or the start timeout passes. (A controller that got the first copy and answers
  // both has its second answer counted as late.)
  bool resend_first_state(const StopFlag& stop) {
    const auto give_up = Clock::now() + to_ns(o_.start_timeout);
    bool got = false;
    while (!got && Clock::now() < give_up && !stop.requested() && !stop_requested_) {
      ++start_resends_;
      got = await_command(stop, write_state());
    }
    spdlog::info("{}: state 0 written {} more times before {}", o_.node_name, start_resends_,
                 got ? "a controller answered it" : "giving up");
    return got;
  }

  void run_lockstep(const StopFlag& stop) {
    for (; step_ < steps_ && !stop.requested() && !stop_requested_;) {
      if (paused_) wait_while_paused(stop);
      apply_scheduled_events();
      bool got = await_command(stop, publish_state());
      if (!got && step_ == 0 && controllers_seen_) got = resend_first_state(stop);
      if (got) {
        command_arrived();
      } else {
        missed_period();
      }
      advance();
    }
    publish_state();  // the state after the last step, for the record
  }

  void take_commands_in_receive_thread() {
    // Nothing may leave a DDS callback.
    try {
      const std::lock_guard lock(command_mutex_);
      const std::uint64_t before = applied_;
      const Taken t = take_commands(false);
      received_ = t.accepted || received_;
      receive_thread_commands_ += applied_ - before;
      if (t.answers_current && writing_lowered_.exchange(false)) {
        set_thread_fifo_priority(stepping_thread_, grant_.fifo_priority);
      }
    } catch (const std::exception& e) {
      spdlog::error("{}: taking a command: {}", o_.node_name, e.what());
    }
  }

  // Whether this thread can change its priority for the state's writes (see PlantOptions).
  void check_state_write_priority() {
    state_write_priority_ = grant_.fifo_priority;
    if (grant_.fifo_priority == 0 || o_.state_write_priority == 0 ||
        o_.state_write_priority == grant_.fifo_priority) {
      return;
    }
    std::string refused = set_thread_fifo_priority(o_.state_write_priority);
    if (refused.empty()) refused = set_thread_fifo_priority(grant_.fifo_priority);
    if (refused.empty()) {
      state_write_priority_ = o_.state_write_priority;
    } else {
      spdlog::info("{}: writing the state at priority {}: {}", o_.node_name, grant_.fifo_priority, refused);
    }
  }

  // This thread only (DDS's threads keep the node's priority). It is back at the node's priority as soon as
  // the command answering the state is in (the receive thread raises it: the observers' copies then go out
  // at once) or, failing that, when the write returns.
  void write_state_at_its_priority() {
    if (state_write_priority_ == grant_.fifo_priority) {
      write_state();
      return;
    }
    set_thread_fifo_priority(state_write_priority_);
    writing_lowered_ = true;
    write_state();
    if (writing_lowered_.exchange(false)) set_thread_fifo_priority(grant_.fifo_priority);
  }

  // Realtime: the commands are taken in DDS's receive thread as they arrive (no wake-up of and switch to this
  // thread on the loop's last hop); this thread steps the arm and publishes the state, holding
  // command_mutex_ except while it sleeps and while it writes the state (at PlantOptions::
  // state_write_priority, so that the wire and then the controller run as soon as the state reaches them).
  void run_realtime(const StopFlag& stop) {
    stepping_thread_ = pthread_self();
    check_state_write_priority();
    const struct CommandsInReceiveThread {
      Plant& plant;
      explicit CommandsInReceiveThread(Plant& p) : plant(p) {
        plant.waitset_.detach(kCommandToken);
        plant.command_reader_.set_data_listener([&p = plant] { p.take_commands_in_receive_thread(); });
      }
      // After `lock` below is released: a listener call in progress may be waiting for the mutex.
      ~CommandsInReceiveThread() {
        plant.command_reader_.set_data_listener({});
        plant.waitset_.attach(plant.command_reader_, kCommandToken);
      }
    } listener(*this);
    std::unique_lock lock(command_mutex_);
    const auto unlocked = [&lock](auto&& f) {
      lock.unlock();
      f();
      lock.lock();
    };
    const auto period = to_ns(o_.dt);
    auto slot = Clock::now();  // when the current state was due
    prepare_state();
    unlocked([&] { write_state_at_its_priority(); });
    lateness_us_.add(0.0);
    for (; step_ < steps_ && !stop.requested() && !stop_requested_;) {
      const auto next = slot + period;
      // Commands arriving during the period: the latest valid one is applied at its end (zero-order hold).
      // Control requests and plant events are taken then too: they act at a step boundary anyway.
      unlocked([&] { sleep_until(next); });
      take_control();
      take_events();
      const bool got = take_commands(false).accepted || received_;  // any the listener has not seen yet
      received_ = false;
      if (got) {
        command_arrived();
      } else {
        note_window(missed_period_windows_, last_state_wall_ns_, wall_time_ns());
        missed_period();
      }
      if (paused_) {
        unlocked([&] { wait_while_paused(stop); });
        slot = Clock::now() - period;  // a pause restarts the schedule; it is not a deadline miss
      }
      apply_scheduled_events();
      advance();
      prepare_state();
      // When the state went out: the write itself returns only after the loop's hops it set off, which
      // preempt this thread.
      const auto now = Clock::now();
      const std::int64_t now_wall = wall_time_ns();  // the miss window ends here, not after the write
      unlocked([&] { write_state_at_its_priority(); });
      slot = slot + period;
      lateness_us_.add(std::chrono::duration<double, std::micro>(now - slot).count());
      if (now > slot + period) {  // the loop fell more than a period behind the wall clock
        ++deadline_misses_;
        note_window(deadline_miss_windows_, now_wall - std::chrono::nanoseconds(now - slot).count(),
                    now_wall);
        slot = now;
      }
    }
  }

  void note_window(std::vector<PlantSummary::MissWindow>& list, std::int64_t from_ns,
                   std::int64_t to_ns) const {
    if (list.size() < PlantSummary::kMaxListedMisses) list.push_back({step_, from_ns, to_ns});
  }

  PlantSummary summary() const {
    PlantSummary s;
    s.steps = step_;
    s.wall_time_s = wall_time_s_;
    s.commands_applied = applied_;
    for (int i = 0; i < 6; ++i) s.rejected[i] = rejected_[i];
    s.late_commands = late_;
    s.missed_periods = missed_total_;
    s.deadline_misses = deadline_misses_;
    s.hold_engagements = hold_engagements_;
    s.saturated_commands = gate_.saturated_count();
    s.failed_writes = failed_writes_;
    s.latency_p50_us = latencies_us_.percentile(0.5);
    s.latency_p99_us = latencies_us_.percentile(0.99);
    s.latency_max_us = latencies_us_.max();
    s.state_lateness_p50_us = lateness_us_.percentile(0.5);
    s.state_lateness_p99_us = lateness_us_.percentile(0.99);
    s.state_lateness_max_us = lateness_us_.max();
    s.fifo_priority = grant_.fifo_priority;
    s.state_write_priority = state_write_priority_;
    s.receive_thread_commands = receive_thread_commands_;
    s.memory_locked = grant_.memory_locked;
    s.cpu = grant_.cpu;
    s.start_resends = start_resends_;
    s.rogue_writers = rogue_writers_;
    s.rogue_commands = rogue_commands_;
    const sim::JointState st = arm_.state();
    s.final_q = st.q;
    s.final_qd = st.qd;
    s.hold_episodes = episodes_;
    s.deadline_miss_windows = deadline_miss_windows_;
    s.missed_period_windows = missed_period_windows_;
    s.published.add(state_writer_).add(status_writer_).add(node_writer_);
    return s;
  }

  const PlantOptions& o_;
  RealtimeGrant grant_;
  // Realtime: what the receive thread (taking commands) and this one (stepping) share. Declared before the
  // readers, so that it outlives a listener call in progress when they go.
  PriorityInheritanceMutex command_mutex_;
  sim::BulletArm arm_;
  CommandGate gate_;
  SafeHold hold_;
  MeasurementNoise noise_;
  tp::Participant participant_;
  tp::PublicationMonitor publications_;
  tp::ParticipantMonitor participants_;
  tp::Topic<msg::JointState> state_topic_;
  tp::Topic<msg::JointCommand> command_topic_;
  tp::Topic<msg::PlantStatus> status_topic_;
  tp::Topic<msg::PlantEvent> event_topic_;
  tp::Topic<msg::SimControl> control_topic_;
  tp::Topic<msg::NodeStatus> node_topic_;
  tp::Writer<msg::JointState> state_writer_;
  tp::Reader<msg::JointCommand> command_reader_;
  tp::Writer<msg::PlantStatus> status_writer_;
  tp::Reader<msg::PlantEvent> event_reader_;
  tp::Reader<msg::SimControl> control_reader_;
  tp::Writer<msg::NodeStatus> node_writer_;
  tp::WaitSet waitset_;
  tp::WaitSet pause_waitset_;
  std::ofstream log_;
  CsvLine csv_;

  // Per-step buffers.
  tp::Sample<msg::JointState> state_msg_;
  sim::JointState truth_;
  Eigen::VectorXd measured_q_, measured_qd_;  // the state published this step (truth plus noise)
  Eigen::VectorXd saturated_, disturbance_, applied_tau_;

  std::vector<PayloadChange> pending_payloads_;
  std::vector<Disturbance> runtime_disturbances_;
  Eigen::VectorXd tau_;
  std::uint64_t steps_ = 0, step_ = 0, applied_ = 0, late_ = 0, missed_ = 0, missed_total_ = 0;
  std::uint64_t deadline_misses_ = 0, hold_engagements_ = 0;
  std::uint64_t rejected_[6] = {};
  std::int64_t last_state_wall_ns_ = 0;
  double wall_time_s_ = 0.0;
  std::uint64_t failed_writes_ = 0;
  LatencyHistogram latencies_us_, lateness_us_;  // constant memory, however long the run
  std::vector<PlantSummary::HoldEpisode> episodes_;
  std::vector<PlantSummary::MissWindow> deadline_miss_windows_, missed_period_windows_;
  std::uint64_t last_commanded_step_ = 0, start_resends_ = 0;
  bool controllers_seen_ = false;  // the expected command writers were matched before step 0
  std::map<std::array<std::uint8_t, 16>, std::string>
      participant_names_;  // alive participants' announced names
  std::vector<CommandWriter> command_writers_;
  std::uint64_t rogue_writers_ = 0, rogue_commands_ = 0;
  bool hold_active_ = false, stop_requested_ = false, paused_ = false;
  // Realtime: a valid command was accepted by the receive thread in the current period; commands it
  // accepted in all; the stepping thread's priority.
  bool received_ = false;
  std::uint64_t receive_thread_commands_ = 0;
  pthread_t stepping_thread_{};
  std::atomic<bool> writing_lowered_{false};  // the stepping thread is at state_write_priority_
  int state_write_priority_ = 0;
};

}  // namespace

std::string PlantSummary::to_json() const {
  std::ostringstream os;
  os.precision(10);
  os << "{\"steps\": " << steps << ", \"wall_time_s\": " << wall_time_s
     << ", \"commands_applied\": " << commands_applied << ", \"rejected\": {\"bad_size\": " << rejected[1]
     << ", \"not_finite\": " << rejected[2] << ", \"out_of_limits\": " << rejected[3]
     << ", \"wrong_source\": " << rejected[4] << ", \"wrong_step\": " << rejected[5]
     << "}, \"late_commands\": " << late_commands << ", \"missed_periods\": " << missed_periods
     << ", \"deadline_misses\": " << deadline_misses << ", \"hold_engagements\": " << hold_engagements
     << ", \"saturated_commands\": " << saturated_commands << ", \"failed_writes\": " << failed_writes
     << ", \"latency_p50_us\": " << latency_p50_us << ", \"latency_p99_us\": " << latency_p99_us
     << ", \"latency_max_us\": " << latency_max_us << ", \"state_lateness_p50_us\": " << state_lateness_p50_us
     << ", \"state_lateness_p99_us\": " << state_lateness_p99_us
     << ", \"state_lateness_max_us\": " << state_lateness_max_us << ", \"fifo_priority\": " << fifo_priority
     << ", \"state_write_priority\": " << state_write_priority
     << ", \"receive_thread_commands\": " << receive_thread_commands
     << ", \"memory_locked\": " << (memory_locked ? "true" : "false") << ", \"cpu\": " << cpu
     << ", \"start_resends\": " << start_resends << ", \"rogue_writers\": " << rogue_writers
     << ", \"rogue_commands\": " << rogue_commands << ", \"final_q\": " << json_vector(final_q)
     << ", \"final_qd\": " << json_vector(final_qd) << ", \"hold_episodes\": [";
  for (std::size_t i = 0; i < hold_episodes.size(); ++i) {
    os << (i ? ", " : "") << "{\"last_commanded_step\": " << hold_episodes[i].last_commanded_step
       << ", \"engaged_step\": " << hold_episodes[i].engaged_step
       << ", \"released_step\": " << hold_episodes[i].released_step << "}";
  }
  os << "]";
  for (const auto& [name, list] : {std::pair{"deadline_miss_windows", &deadline_miss_windows},
                                   std::pair{"missed_period_windows", &missed_period_windows}}) {
    os << ", \"" << name << "\": [";
    for (std::size_t i = 0; i < list->size(); ++i) {
      const MissWindow& w = (*list)[i];
      os << (i ? ", " : "") << "[" << w.step << ", " << w.from_ns << ", " << w.to_ns << "]";
    }
    os << "]";
  }
  os << ", \"published\": " << published.to_json() << "}";
  return os.str();
}

PlantSummary run_plant(const PlantOptions& options) {
  RealtimeGrant grant;
  if (options.mode == ClockMode::realtime) {
    // Before the participant exists, so DDS's receive threads inherit the scheduling class.
    grant = enter_realtime(options.realtime_priority, options.lock_memory, options.realtime_cpu);
    if (!grant.refused.empty()) {
      spdlog::info("{}: running without {}", options.node_name, grant.refused);
    }
  }
  Plant plant(options, grant);
  const StopFlag& stop = StopFlag::process();
  PlantSummary summary = plant.run(stop);
  if (!options.summary_path.empty()) write_summary_file(options.summary_path, summary.to_json());
  return summary;
}

}  // namespace ntvarm::plant
