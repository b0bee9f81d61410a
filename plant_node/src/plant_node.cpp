#include "ntvarm/plant/plant_node.hpp"

#include <spdlog/spdlog.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/node/wall_clock.hpp"
#include "ntvarm/plant/command_gate.hpp"
#include "ntvarm/plant/measurement_noise.hpp"
#include "ntvarm/sim/bullet_arm.hpp"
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

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k =
      static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(p * (v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::string json_vector(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os.precision(17);
  os << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v(i);
  os << "]";
  return os.str();
}

// Everything the loop needs, built once.
class Plant {
 public:
  explicit Plant(const PlantOptions& o)
      : o_(o),
        arm_(o.model, o.dt),
        gate_(gate_config(o)),
        hold_(o.model, o.hold_mode, o.hold_damping),
        noise_(o.events.noise),
        participant_(tp::node_participant(o.domain_id, o.loopback, o.topic_remap)),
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
        waitset_(participant_) {
    o.events.validate(o.model.dof());
    const auto n = static_cast<Eigen::Index>(o.model.dof());
    const Eigen::VectorXd q0 = o.q0.size() ? o.q0 : Eigen::VectorXd::Zero(n);
    const Eigen::VectorXd qd0 = o.qd0.size() ? o.qd0 : Eigen::VectorXd::Zero(n);
    arm_.set_state(q0, qd0);
    tau_ = hold_.torque(q0, qd0);  // until the first command: hold where we are
    waitset_.attach(command_reader_, kCommandToken);
    waitset_.attach(control_reader_, kControlToken);
    steps_ = static_cast<std::uint64_t>(std::llround(o.duration / o.dt));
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
    publish_status();
    publish_node(msg::NodeState{ntvarm_msg_NODE_FINISHED}, "finished");
    state_writer_.wait_for_acknowledgments(std::chrono::seconds(2));
    return summary();
  }

 private:
  static constexpr std::int64_t kCommandToken = 1;
  static constexpr std::int64_t kControlToken = 2;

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

  void publish_state() {
    const sim::JointState truth = arm_.state();
    Eigen::VectorXd q = truth.q, qd = truth.qd;
    noise_.apply(q, qd);
    tp::Sample<msg::JointState> s;
    s->robot_id = o_.robot_id;
    s->step = step_;
    s->sim_time = static_cast<double>(step_) * o_.dt;
    s->source_wall_time_ns = wall_time_ns();
    tp::assign_joints(s->q, q, "q");
    tp::assign_joints(s->qd, qd, "qd");
    tp::assign_joints(s->q_true, truth.q, "q_true");
    tp::assign_joints(s->qd_true, truth.qd, "qd_true");
    s->flags =
        (noise_.active() ? ntvarm_msg_STATE_NOISY : 0u) | (hold_active_ ? ntvarm_msg_STATE_HOLD_ACTIVE : 0u);
    last_state_wall_ns_ = s->source_wall_time_ns;
    last_state_q_ = q;
    last_state_qd_ = qd;
    // A reliable writer blocks (up to its max blocking time) while a reader that died has not been dropped by
    // discovery yet; the write then fails. The plant must outlive any peer, so it counts and carries on.
    try {
      state_writer_.write(s);
    } catch (const std::exception& e) {
      if (failed_writes_++ % 100 == 0) {
        spdlog::warn("{}: publishing state {} failed ({} so far): {}", o_.node_name, step_, failed_writes_,
                     e.what());
      }
    }
  }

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
    try {
      status_writer_.write(s);
    } catch (const std::exception& e) {
      ++failed_writes_;
      spdlog::warn("{}: publishing the plant status failed: {}", o_.node_name, e.what());
    }
  }

  // Takes every command waiting; returns true when one answering `expected` was accepted into tau_.
  bool take_commands(bool exact_step) {
    bool got = false;
    command_reader_.take_each([&](const msg::JointCommand& c, const tp::SampleInfo&) {
      if (c.robot_id != o_.robot_id) return;  // another robot's command (keyed instances share the topic)
      const std::string_view source = tp::to_string_view(c.source);
      const Eigen::Map<const Eigen::VectorXd> tau = tp::view(c.tau);
      if (exact_step && c.step < step_ && (o_.source.empty() || source == o_.source)) {
        ++late_;  // answers a step we already left (after a timeout)
        return;
      }
      Eigen::VectorXd saturated;
      const Verdict v = gate_.check(source, c.step, step_, exact_step, tau, saturated);
      if (v != Verdict::accepted) {
        if (rejected_[static_cast<int>(v)]++ == 0 || rejected_[static_cast<int>(v)] % 1000 == 0) {
          spdlog::warn("{}: rejected command for step {} from '{}': {} ({} so far)", o_.node_name, c.step,
                       source, describe(v), rejected_[static_cast<int>(v)]);
        }
        return;
      }
      if (c.source_wall_time_ns > 0 && last_state_wall_ns_ > 0 && c.step == step_) {
        latencies_us_.push_back(static_cast<double>(wall_time_ns() - last_state_wall_ns_) * 1e-3);
      }
      if (!exact_step && c.step + 1 < step_) ++late_;
      tau_ = saturated;
      ++applied_;
      got = got || c.step == step_ || !exact_step;
    });
    return got;
  }

  void handle_control(const StopFlag& stop) {
    control_reader_.take_each([&](const msg::SimControl& c, const tp::SampleInfo&) {
      if (c.robot_id != o_.robot_id) return;
      if (c.command == ntvarm_msg_SIM_STOP) stop_requested_ = true;
      if (c.command == ntvarm_msg_SIM_PAUSE) paused_ = true;
      if (c.command == ntvarm_msg_SIM_RESUME) paused_ = false;
    });
    event_reader_.take_each([&](const msg::PlantEvent& e, const tp::SampleInfo&) {
      if (e.robot_id != o_.robot_id) return;
      apply_runtime_event(e);
    });
    while (paused_ && !stop_requested_ && !stop.requested()) {
      waitset_.wait(std::chrono::milliseconds(50));
      control_reader_.take_each([&](const msg::SimControl& c, const tp::SampleInfo&) {
        if (c.robot_id != o_.robot_id) return;
        if (c.command == ntvarm_msg_SIM_STOP) stop_requested_ = true;
        if (c.command == ntvarm_msg_SIM_RESUME) paused_ = false;
      });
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

  Eigen::VectorXd applied_torque() {
    const double t = static_cast<double>(step_) * o_.dt;
    const auto n = static_cast<Eigen::Index>(o_.model.dof());
    Eigen::VectorXd tau = tau_ + o_.events.disturbance(t, n);
    for (const Disturbance& d : runtime_disturbances_) {
      if (t >= d.start && t < d.stop) tau += d.amplitude;
    }
    return tau;
  }

  void missed_period() {
    ++missed_;
    ++missed_total_;
    if (!hold_active_ && missed_ >= static_cast<std::uint64_t>(std::max(1, o_.hold_after))) {
      hold_active_ = true;
      ++hold_engagements_;
      episodes_.push_back({last_commanded_step_, step_, 0});
      spdlog::warn("{}: no valid command for {} periods at step {}: safe hold engaged", o_.node_name, missed_,
                   step_);
      publish_status();
    }
    if (hold_active_) {
      const sim::JointState s = arm_.state();
      tau_ = hold_.torque(s.q, s.qd);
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
    const Eigen::VectorXd tau = applied_torque();
    if (log_.is_open()) {
      const sim::JointState truth = arm_.state();
      log_ << step_ << "," << static_cast<double>(step_) * o_.dt;
      const Eigen::VectorXd* fields[] = {&last_state_q_, &last_state_qd_, &truth.q, &truth.qd, &tau};
      for (const Eigen::VectorXd* v : fields) {
        for (Eigen::Index i = 0; i < v->size(); ++i) log_ << "," << (*v)(i);
      }
      log_ << "," << (hold_active_ ? 1 : 0) << "\n";
    }
    arm_.step(tau);
    ++step_;
    if (o_.status_every > 0 && step_ % static_cast<std::uint64_t>(o_.status_every) == 0) publish_status();
  }

  void run_lockstep(const StopFlag& stop) {
    for (; step_ < steps_ && !stop.requested() && !stop_requested_;) {
      handle_control(stop);
      apply_scheduled_events();
      publish_state();
      const auto deadline = Clock::now() + to_ns(o_.lockstep_timeout);
      bool got = take_commands(true);
      while (!got && Clock::now() < deadline && !stop.requested()) {
        waitset_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()));
        got = take_commands(true);
      }
      if (got) {
        command_arrived();
      } else {
        missed_period();
      }
      advance();
    }
    publish_state();  // the state after the last step, for the record
  }

  void run_realtime(const StopFlag& stop) {
    const auto period = to_ns(o_.dt);
    auto next = Clock::now();
    publish_state();
    for (; step_ < steps_ && !stop.requested() && !stop_requested_;) {
      next += period;
      // Collect commands during the period; the latest valid one is applied at its end (zero-order hold).
      bool got = false;
      while (Clock::now() < next) {
        waitset_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(next - Clock::now()));
        got = take_commands(false) || got;
      }
      got = take_commands(false) || got;
      handle_control(stop);
      if (got) {
        command_arrived();
      } else {
        missed_period();
      }
      apply_scheduled_events();
      advance();
      publish_state();
      const auto now = Clock::now();
      if (now > next + period) {  // the loop fell more than a period behind the wall clock
        ++deadline_misses_;
        next = now;
      }
    }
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
    s.latency_p50_us = percentile(latencies_us_, 0.5);
    s.latency_p99_us = percentile(latencies_us_, 0.99);
    s.latency_max_us =
        latencies_us_.empty() ? 0.0 : *std::max_element(latencies_us_.begin(), latencies_us_.end());
    const sim::JointState st = arm_.state();
    s.final_q = st.q;
    s.final_qd = st.qd;
    s.hold_episodes = episodes_;
    return s;
  }

  const PlantOptions& o_;
  sim::BulletArm arm_;
  CommandGate gate_;
  SafeHold hold_;
  MeasurementNoise noise_;
  tp::Participant participant_;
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
  std::ofstream log_;

  std::vector<PayloadChange> pending_payloads_;
  std::vector<Disturbance> runtime_disturbances_;
  Eigen::VectorXd tau_, last_state_q_, last_state_qd_;
  std::uint64_t steps_ = 0, step_ = 0, applied_ = 0, late_ = 0, missed_ = 0, missed_total_ = 0;
  std::uint64_t deadline_misses_ = 0, hold_engagements_ = 0;
  std::uint64_t rejected_[6] = {};
  std::int64_t last_state_wall_ns_ = 0;
  double wall_time_s_ = 0.0;
  std::uint64_t failed_writes_ = 0;
  std::vector<double> latencies_us_;
  std::vector<PlantSummary::HoldEpisode> episodes_;
  std::uint64_t last_commanded_step_ = 0;
  bool hold_active_ = false, stop_requested_ = false, paused_ = false;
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
     << ", \"saturated_commands\": " << saturated_commands << ", \"latency_p50_us\": " << latency_p50_us
     << ", \"latency_p99_us\": " << latency_p99_us << ", \"latency_max_us\": " << latency_max_us
     << ", \"final_q\": " << json_vector(final_q) << ", \"final_qd\": " << json_vector(final_qd)
     << ", \"hold_episodes\": [";
  for (std::size_t i = 0; i < hold_episodes.size(); ++i) {
    os << (i ? ", " : "") << "{\"last_commanded_step\": " << hold_episodes[i].last_commanded_step
       << ", \"engaged_step\": " << hold_episodes[i].engaged_step
       << ", \"released_step\": " << hold_episodes[i].released_step << "}";
  }
  os << "]}";
  return os.str();
}

PlantSummary run_plant(const PlantOptions& options) {
  Plant plant(options);
  const StopFlag& stop = StopFlag::process();
  PlantSummary summary = plant.run(stop);
  if (!options.summary_path.empty()) {
    std::ofstream(options.summary_path) << summary.to_json() << "\n";
  }
  return summary;
}

}  // namespace ntvarm::plant
