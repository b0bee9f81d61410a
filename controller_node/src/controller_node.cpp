#include "ntvarm/controller/controller_node.hpp"

#include <spdlog/spdlog.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "ntvarm/controller/adaptive_state_file.hpp"
#include "ntvarm/controller/command_log.hpp"
#include "ntvarm/controller/controller_host.hpp"
#include "ntvarm/controller/node_controllers.hpp"
#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/node/node_status_writer.hpp"
#include "ntvarm/node/observers.hpp"
#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/node/peer_matches.hpp"
#include "ntvarm/node/publish_or_count.hpp"
#include "ntvarm/node/request_ledger.hpp"
#include "ntvarm/node/saturating_seconds.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/node/wall_clock.hpp"
#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/transport/data_listener.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::controller {

namespace tp = ntvarm::transport;
using Clock = std::chrono::steady_clock;

static_assert(kFallback == ntvarm_msg_COMMAND_FALLBACK && kBlending == ntvarm_msg_COMMAND_BLENDING &&
              kStale == ntvarm_msg_COMMAND_STALE);

namespace {

constexpr std::string_view kShadowTopic = "ntvarm/shadow_command";
// Request ids of the configuration's scheduled switches (the n-th is this + n): far above the clock-based
// ids of ntv switch, so the two never meet.
constexpr std::uint64_t kScheduledRequestIds = 0xF000000000000000ULL;

std::chrono::nanoseconds to_ns(double seconds) { return node::seconds_to_ns(seconds); }

// Strings going into bounded message fields are cut to fit instead of failing the write.
std::string fit(const std::string& s, std::size_t bound) {
  return s.size() <= bound ? s : s.substr(0, bound);
}

class Node {
 public:
  explicit Node(const NodeOptions& o)
      : o_(o),
        host_(
            o.config.host,
            [&o](const std::string& type, const ControllerParams& params) {
              return make_node_controller(type, o.model, params, o.allow_test_controllers, o.python_laws);
            },
            o.model.dof()),
        trajectory_(make_trajectory(o.config.trajectory, o.model.dof())),
        participant_(tp::node_participant(o.domain_id, o.loopback, o.topic_remap, o.participant)),
        state_topic_(participant_),
        command_topic_(participant_),
        shadow_topic_(participant_, kShadowTopic),
        select_topic_(participant_),
        status_topic_(participant_),
        estimate_topic_(participant_),
        node_topic_(participant_),
        state_reader_(participant_, state_topic_, tp::QosProfile::keep_all()),
        command_writer_(participant_, command_topic_, participant_.never_blocking()),
        shadow_writer_(participant_, shadow_topic_, participant_.never_blocking()),
        select_reader_(participant_, select_topic_, tp::QosProfile::keep_all()),
        status_writer_(participant_, status_topic_, tp::QosProfile::status_log()),
        estimate_reader_(participant_, estimate_topic_, tp::QosProfile::keep_all()),
        node_reader_(participant_, node_topic_, tp::QosProfile::latched(8).across_runs()),
        node_status_(participant_, node_topic_, o.node_name, "controller", o.robot_id),
        waitset_(participant_),
        estimate_waitset_(participant_),
        hold_data_(o.model),
        state_filter_(participant_, o.state_writers),
        estimate_filter_(participant_, o.estimate_writers),
        reader_names_(participant_),
        observers_(node::parse_observers(o.observers)) {
    if (o.node_name.empty() || o.node_name.size() > 31) {
      throw std::invalid_argument("node name '" + o.node_name + "' must have 1 to 31 characters");
    }
    waitset_.attach(state_reader_, 1);
    waitset_.attach(select_reader_, 2);
    waitset_.attach(estimate_reader_, 3);
    waitset_.attach(node_reader_, 4);
    estimate_waitset_.attach(estimate_reader_, 3);
    if (!o.command_log.empty()) log_ = std::make_unique<CommandLog>(o.command_log, o.model.dof());
    if (!o.load_state.empty())
      host_.restore_adaptive_state(o.config.host.active, read_adaptive_state(o.load_state));
  }

  NodeSummary run(const StopFlag& stop) {
    publish_node(ntvarm_msg_NODE_STARTING, "waiting for its peers");
    wait_for_peers(stop);
    publish_node(ntvarm_msg_NODE_READY, "waiting for the plant");
    publish_status(0);
    spdlog::info("{}: robot {} ({} joints), controllers [{}], active '{}'", o_.node_name, o_.robot_id,
                 o_.model.dof(), join(host_.names()), host_.status().active);
    const auto started = Clock::now();
    bool warned = false;
    while (!stop.requested() && !finished_) {
      std::unique_lock lock(mutex_, std::defer_lock);
      waitset_.wait(std::chrono::milliseconds(50));
      lock.lock();
      handle_node_status();
      handle_selects();
      handle_estimates();
      handle_states(stop);
      if (plant_lost()) break;
      if (!running_ && !warned && Clock::now() - started > to_ns(o_.start_timeout)) {
        spdlog::warn("{}: no joint state after {} s; still waiting", o_.node_name, o_.start_timeout);
        warned = true;
      }
      if (plant_finished_) {
        handle_states(stop);  // whatever the plant sent before it finished
        finished_ = true;
      }
      if (running_ && !answering_in_receive_thread_) answer_in_receive_thread(stop);
    }
    state_listener_.reset();  // waits for a call in progress
    publish_status(last_step_.value_or(0));
    if (!plant_lost_.empty()) {
      failure_announcement().announce(plant_lost_);
      if (!o_.save_state.empty()) save_state();
      throw std::runtime_error(plant_lost_);
    }
    publish_node(ntvarm_msg_NODE_FINISHED, "finished");
    command_writer_.wait_for_acknowledgments(std::chrono::seconds(1));
    status_writer_.wait_for_acknowledgments(std::chrono::milliseconds(500));
    if (!o_.save_state.empty()) save_state();
    return summary();
  }

 private:
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

  template <class T>
  bool publish(const tp::Writer<T>& writer, const tp::Sample<T>& sample) {
    return publish_or_count(writer, sample, o_.node_name, failed_writes_);
  }

  void publish_node(msg::NodeState state, const std::string& detail) {
    node_status_.publish(state, last_step_.value_or(0), detail, failed_writes_);
  }

  void publish_status(std::uint64_t step) {
    const HostStatus h = host_.status();
    tp::Sample<msg::ControllerStatus> s;
    s->robot_id = o_.robot_id;
    s->step = step;
    tp::assign_string(s->active, fit(h.active, 32), "active");
    tp::assign_string(s->previous, fit(h.previous, 32), "previous");
    s->switch_count = h.switch_count;
    s->adaptive_state_norm = std::isfinite(h.adaptive_state_norm) ? h.adaptive_state_norm : -1.0;
    tp::assign_string(s->last_event, fit(latest_event_, 128), "last_event");
    s->fallback_active = h.fallback_active;
    s->last_request_id = last_request_id_;
    s->last_request_accepted = last_request_accepted_;
    publish(status_writer_, s);
    published_switch_count_ = h.switch_count;
    published_fallback_ = h.fallback_active;
    published_events_ = host_.events().size();
  }

  void handle_node_status() {
    node_reader_.take_each([&](const msg::NodeStatus& s, const tp::SampleInfo& info) {
      const std::string name(tp::to_string_view(s.node));
      if (tp::to_string_view(s.run_id) != o_.participant.run_id) return;  // another run on the domain
      // With its peers named, a status counts only from the participant that announces that node.
      if (info.valid_data && state_filter_.filtering() &&
          reader_names_.node_of(info.publication_handle) != name) {
        drop("node_status_spoofed");
        return;
      }
      if (!info.valid_data) {
        // Only the key: the node's status has no writer any more (it ended, or discovery dropped it).
        if (info.instance_alive) return;
        if (plant_names_.count(name) != 0 && running_ && !plant_finished_ && plant_lost_.empty()) {
          plant_lost_ = "the plant '" + name + "' is gone (its status has no writer) after step " +
                        std::to_string(last_step_.value_or(0));
          spdlog::error("{}: {}; stopping", o_.node_name, plant_lost_);
        }
        // An estimator that finished (at the end of the run) is not missed.
        if (estimator_names_.count(name) != 0 && finished_estimators_.count(name) == 0)
          estimator_silent("the estimator '" + name + "' is gone");
        return;
      }
      if (s.robot_id != o_.robot_id) return;
      const std::string_view role = tp::to_string_view(s.role);
      if (role == "plant") plant_names_.insert(name);
      if (role == "estimator") estimator_names_.insert(name);
      if (role == "plant" && s.state == ntvarm_msg_NODE_FINISHED) {
        spdlog::info("{}: plant '{}' finished at step {}", o_.node_name, tp::to_string_view(s.node), s.step);
        plant_finished_ = true;
      }
      if (role == "plant" && s.state == ntvarm_msg_NODE_FAILED && running_ && plant_lost_.empty()) {
        plant_lost_ = "the plant '" + std::string(tp::to_string_view(s.node)) + "' failed (" +
                      std::string(tp::to_string_view(s.detail)) + ")";
      }
      if (role == "estimator" && s.state == ntvarm_msg_NODE_FINISHED) finished_estimators_.insert(name);
      if (role == "estimator" && s.state == ntvarm_msg_NODE_FAILED)
        estimator_silent("the estimator '" + name + "' failed (" + std::string(tp::to_string_view(s.detail)) +
                         ")");
    });
  }

  // The plant is gone when it reported a failure or its state writer disappeared (a killed process is dropped
  // by discovery once its lease expires) after the run began. The node says so, and run() ends failed.
  bool plant_lost() {
    if (!plant_lost_.empty()) return true;
    if (!running_ || plant_finished_ || !plant_writer_) return false;
    const auto now = Clock::now();
    if (now < next_plant_check_) return false;
    next_plant_check_ = now + std::chrono::milliseconds(200);
    if (state_reader_.matched_writers() > 0) return false;
    handle_node_status();  // a plant that finished says so before its writers go
    if (plant_finished_ || !plant_lost_.empty()) return !plant_lost_.empty();
    plant_lost_ = "the plant is gone: no writer of the joint state since step " +
                  std::to_string(last_step_.value_or(0));
    spdlog::error("{}: {}; stopping", o_.node_name, plant_lost_);
    return true;
  }

  // Stops the lockstep wait for estimates until one arrives again; says so once per silence.
  void estimator_silent(const std::string& why) {
    if (estimates_silent_ || o_.config.estimate_every == 0) return;
    estimates_silent_ = true;
    silent_since_stamp_ = arrived_stamp_;
    spdlog::warn("{}: {}: going on with the last estimate without waiting for new ones", o_.node_name, why);
    latest_event_ = "estimator silent: " + why;
    publish_status(last_step_.value_or(0));
  }

  void handle_selects() {
    bool any = false;
    select_reader_.take_each([&](const msg::ControllerSelect& s, const tp::SampleInfo&) {
      if (s.robot_id != o_.robot_id) return;
      ++selects_;
      // Requesters re-send until they see their answer: act on the first copy, answer each repeat with the
      // first verdict (nothing while the request is pending: its answer follows when it resolves).
      if (!requests_.first_time(s.request_id)) {
        requests_.count_repeat();
        if (const auto v = requests_.verdict(s.request_id)) answer_again(s.request_id, *v);
        return;
      }
      any = true;
      submit_switch(std::string(tp::to_string_view(s.controller)), s.at_step, s.blend_steps, s.request_id);
    });
    if (any) resolve_outcomes(last_step_.value_or(0));
  }

  void submit_switch(const std::string& name, std::uint64_t at_step, std::uint32_t blend,
                     std::uint64_t request_id) {
    ++requests_seen_;
    spdlog::info("{}: request {}: switch to '{}' at step {} (blend {})", o_.node_name, request_id, name,
                 at_step, blend);
    host_.request_switch(name, at_step, blend, request_id);
  }

  struct Verdict {
    bool accepted = false;
    std::string detail;
  };

  void answer_again(std::uint64_t id, const Verdict& v) {
    last_request_id_ = id;
    last_request_accepted_ = v.accepted;
    latest_event_ = v.detail;
    publish_status(last_step_.value_or(0));
  }

  void resolve_outcomes(std::uint64_t step) {
    bool any = false;
    for (const SwitchOutcome& r : host_.take_outcomes()) {
      last_request_id_ = r.request_id;
      last_request_accepted_ = r.accepted;
      latest_event_ =
          (r.accepted ? "request " : "request refused ") + std::to_string(r.request_id) + ": " + r.detail;
      requests_.decide(r.request_id, Verdict{r.accepted, latest_event_});
      if (r.accepted) {
        spdlog::info("{}: {}", o_.node_name, latest_event_);
      } else {
        spdlog::warn("{}: {}", o_.node_name, latest_event_);
      }
      any = true;
    }
    if (any) publish_status(step);
  }

  void drop(const char* reason) { ++dropped_[reason]; }

  // A step beyond the last state's by more than max_step_gap: a corrupted or forged step.
  bool beyond_gap(std::uint64_t step) const {
    const std::uint64_t base = last_step_.value_or(0);
    return step > base && step - base > o_.max_step_gap;
  }

  void handle_estimates() {
    estimate_reader_.take_each([&](const msg::ParameterEstimate& e, const tp::SampleInfo& info) {
      if (e.robot_id != o_.robot_id) return;
      if (!estimate_filter_.accepts(info.publication_handle)) {
        if (dropped_["estimate_wrong_writer"]++ == 0)
          spdlog::warn("{}: ignoring estimates from {}", o_.node_name,
                       estimate_filter_.refused_writers().back());
        return;
      }
      if (beyond_gap(e.step)) return drop("estimate_step_jump");
      if (arrived_stamp_ && e.step <= *arrived_stamp_) return drop("estimate_old_step");
      // Whether such an estimate reached this node before the estimator was stopped is timing: none is used.
      if (after_estimator_stop(e.step)) return drop("estimate_after_estimator_stop");
      ++estimates_;
      arrived_stamp_ = e.step;  // arrived, so a lockstep run does not wait for it again, used or not
      const Eigen::VectorXd p = tp::view(e.parameters);
      if (!e.valid) return;
      if (!host_.offer_estimate(e.step, p)) {
        spdlog::warn("{}: ignored the estimate of step {} from '{}' ({} values)", o_.node_name, e.step,
                     tp::to_string_view(e.estimator), p.size());
      }
    });
  }

  // Lockstep: an estimate that would apply at or after the step before which the launcher stops the
  // estimator for good (a scenario fault): the run goes on with the estimate it has, at exactly that step.
  bool after_estimator_stop(std::uint64_t stamp) const {
    const std::uint64_t stop = o_.config.run.estimator_stop_step;
    return o_.lockstep && stop > 0 && stamp + host_.estimate_latency_steps() >= stop;
  }

  // Says once that the estimator's scheduled stop came: no estimate is awaited from here on.
  void note_estimator_stopped(std::uint64_t k) {
    if (estimator_stop_noted_) return;
    estimator_stop_noted_ = true;
    spdlog::info(
        "{}: step {}: the estimator is stopped before step {} (a scenario fault): going on with the "
        "last estimate without waiting for new ones",
        o_.node_name, k, o_.config.run.estimator_stop_step);
    latest_event_ = "estimator stopped before step " + std::to_string(o_.config.run.estimator_stop_step);
    publish_status(last_step_.value_or(0));
  }

  // The stamp the estimate for step k comes from: the newest multiple of E with k_e + L <= k.
  std::optional<std::uint64_t> awaited_stamp(std::uint64_t k) const {
    const std::uint64_t every = o_.config.estimate_every, latency = host_.estimate_latency_steps();
    if (every == 0 || k < latency + every) return std::nullopt;
    return (k - latency) / every * every;
  }

  // Once running: states are answered in DDS's receive thread as they arrive, instead of the receive
  // thread waking this one (a wake-up and a switch fewer on the loop's hop through the controller). This
  // thread goes on with estimates, selections, node states and the end of the run; mutex_ keeps the two
  // apart. (The first state is answered here: it waits for the plant's command reader.) In lockstep a state
  // whose estimate has not come is left to this thread, and so is a state that arrives while this thread
  // holds the mutex: the receive thread must not wait, as the estimate may come through it.
  void answer_in_receive_thread(const StopFlag& stop) {
    waitset_.detach(1);
    answering_in_receive_thread_ = true;
    state_listener_ = tp::DataListener(state_reader_, [this, &stop] {
      // Nothing may leave a DDS callback; a failed write is counted where it happens.
      try {
        std::unique_lock lock(mutex_, std::defer_lock);
        if (!o_.lockstep) {
          lock.lock();
        } else if (!lock.try_lock()) {
          waitset_.wake();
          return;
        }
        if (finished_) return;
        const std::uint64_t before = states_;
        handle_states(stop, /*may_wait=*/!o_.lockstep);
        receive_thread_states_ += states_ - before;
        if (finished_) waitset_.wake();
      } catch (const std::exception& e) {
        spdlog::error("{}: answering a state: {}", o_.node_name, e.what());
      }
    });
  }

  // Lockstep: wait for the estimate step k needs. It waits as long as the estimator is there (saying so every
  // estimate_timeout) and fails the run after estimate_wait_limit; it goes on without the estimate (false:
  // the command is stale, the run timing-dependent) only when the estimator announced its end or failure.
  bool wait_for_estimate(std::uint64_t k, const StopFlag& stop) {
    const auto stamp = awaited_stamp(k);
    if (!o_.lockstep || !stamp || (given_up_stamp_ && *given_up_stamp_ >= *stamp)) return true;
    if (after_estimator_stop(*stamp)) {
      note_estimator_stopped(k);
      return false;
    }
    const auto have = [&] { return arrived_stamp_ && *arrived_stamp_ >= *stamp; };
    if (estimates_silent_) {
      handle_estimates();
      if (!arrived_stamp_ || arrived_stamp_ == silent_since_stamp_) return false;  // still silent
      estimates_silent_ = false;
      spdlog::info("{}: estimates are back (stamp {}); waiting for them again", o_.node_name,
                   *arrived_stamp_);
    }
    if (!have()) handle_estimates();  // a newer one may wait: the host applies it by its stamp
    if (have()) {
      consecutive_timeouts_ = 0;
      return true;
    }
    const auto started = Clock::now();
    auto next_note = started + std::max(to_ns(o_.estimate_timeout), to_ns(1.0));
    while (!stop.requested()) {
      estimate_waitset_.wait(std::chrono::milliseconds(20));
      handle_estimates();
      if (have()) {
        consecutive_timeouts_ = 0;
        return true;
      }
      handle_node_status();
      if (estimates_silent_) {
        ++estimate_timeouts_;
        given_up_stamp_ = stamp;
        timing_dependent_ = true;
        return false;
      }
      const auto now = Clock::now();
      const double waited = std::chrono::duration<double>(now - started).count();
      if (waited > o_.estimate_wait_limit) {
        const std::string why = "no estimate stamped " + std::to_string(*stamp) + " for step " +
                                std::to_string(k) + " after " + std::to_string(o_.estimate_wait_limit) +
                                " s (lockstep does not go on without it)";
        failure_announcement().announce(why);
        throw std::runtime_error(why);
      }
      if (o_.estimate_give_up_after > 0 && waited >= o_.estimate_timeout) {
        // Asked for: go on with the estimate it has (a result that depends on the timing, said so).
        ++estimate_timeouts_;
        given_up_stamp_ = stamp;
        timing_dependent_ = true;
        spdlog::warn("{}: no estimate stamped {} within {} s for step {}; going on with the last one",
                     o_.node_name, *stamp, o_.estimate_timeout, k);
        if (++consecutive_timeouts_ >= o_.estimate_give_up_after)
          estimator_silent("no estimate for " + std::to_string(consecutive_timeouts_) + " periods in a row");
        return false;
      }
      if (now >= next_note) {
        ++slow_estimates_;
        spdlog::warn("{}: step {}: still waiting for the estimate stamped {} ({:.1f} s)", o_.node_name, k,
                     *stamp, waited);
        next_note = now + std::max(to_ns(o_.estimate_timeout), to_ns(1.0));
      }
    }
    return false;
  }

  // Whether step k's estimate is here (or k needs none): then answering k does not wait.
  bool estimate_at_hand(std::uint64_t k) {
    const auto stamp = awaited_stamp(k);
    if (!o_.lockstep || !stamp || (given_up_stamp_ && *given_up_stamp_ >= *stamp)) return true;
    if (after_estimator_stop(*stamp)) return true;  // not awaited
    if (estimates_silent_) return false;            // wait_for_estimate decides what that means
    const auto have = [&] { return arrived_stamp_ && *arrived_stamp_ >= *stamp; };
    // The host applies an estimate by its stamp, so a newer one may as well be taken later (this thread is
    // woken by every estimate anyway).
    if (!have()) handle_estimates();
    return have();
  }

  // may_wait false (the receive thread): a state that would wait for its estimate, and those after it, are
  // kept for this thread, which is woken to answer them.
  void handle_states(const StopFlag& stop, bool may_wait = true) {
    // keep_all may hand over several states; answer them in step order. Each is answered where it lies (the
    // reader's buffer, valid until its next take, or the states deferred before): only a state deferred to
    // the other thread is copied.
    const std::vector<tp::Sample<msg::JointState>> deferred = std::move(deferred_states_);
    deferred_states_.clear();
    states_at_hand_.clear();
    for (const auto& d : deferred) states_at_hand_.push_back(&d.get());
    state_reader_.take_each([&](const msg::JointState& s, const tp::SampleInfo& info) {
      if (s.robot_id != o_.robot_id) {
        ++other_robot_;
        return;
      }
      if (!state_filter_.accepts(info.publication_handle)) {
        if (dropped_["state_wrong_writer"]++ == 0)
          spdlog::warn("{}: ignoring states from {}", o_.node_name, state_filter_.refused_writers().back());
        return;
      }
      // Follow the first writer of this robot's states: a stray writer with other step numbers must not
      // derail the step sequence of the plant's.
      if (!plant_writer_) plant_writer_ = info.publication_handle;
      if (info.publication_handle != *plant_writer_) {
        if (foreign_++ == 0)
          spdlog::warn("{}: ignoring states of robot {} from a second writer", o_.node_name, o_.robot_id);
        return;
      }
      // Checked before anything is kept: a step far beyond the last one would make every later state look
      // old.
      if (beyond_gap(s.step)) return drop("state_step_jump");
      states_at_hand_.push_back(&s);
    });
    std::vector<const msg::JointState*>& states = states_at_hand_;
    std::stable_sort(states.begin(), states.end(),
                     [](const auto* a, const auto* b) { return a->step < b->step; });
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (stop.requested() || finished_) return;
      if (!may_wait && !estimate_at_hand(states[i]->step)) {
        for (std::size_t j = i; j < states.size(); ++j) deferred_states_.emplace_back(*states[j]);
        waitset_.wake();
        return;
      }
      handle_state(*states[i], stop);
    }
  }

  void handle_state(const msg::JointState& s, const StopFlag& stop) {
    ++states_;
    if (!running_) {
      wait_for_command_readers(stop);
      running_ = true;
      publish_node(ntvarm_msg_NODE_RUNNING, "running");
    }
    if (last_step_ && s.step <= *last_step_) {
      if (duplicates_++ == 0 || duplicates_ % 1000 == 0) {
        spdlog::warn("{}: ignored state of step {} (already at {}; {} so far)", o_.node_name, s.step,
                     *last_step_, duplicates_);
      }
      return;
    }
    request_scheduled_switches(s);
    const auto n = static_cast<std::uint32_t>(o_.model.dof());
    HostOutput out;
    ControlInput in;
    bool computed = false;  // by the host's laws (not a skipped step's hold torque)
    const bool sizes_ok = s.q._length == n && s.qd._length == n && s.q._buffer && s.qd._buffer;
    if (sizes_ok) {
      in.q = tp::view(s.q);
      in.qd = tp::view(s.qd);
      in.time = s.sim_time;
    }
    if (!sizes_ok || !host_.valid_state(in)) {
      if (bad_states_++ == 0 || bad_states_ % 1000 == 0) {
        spdlog::warn(
            "{}: unusable state of step {} ({} q, {} qd values for {} joints, or not finite; {} so far): "
            "hold torque sent",
            o_.node_name, s.step, s.q._length, s.qd._length, n, bad_states_);
      }
      out = host_.skip_step(s.step);
    } else {
      const bool estimate_ok = wait_for_estimate(s.step, stop);
      const TrajectoryPoint d = trajectory_.at(s.sim_time);
      in.q_desired = d.q;
      in.qd_desired = d.qd;
      in.qdd_desired = d.qdd;
      // The plant holds (this node was started or restarted after its predecessor stopped answering, or its
      // own commands stopped reaching the plant for hold_after periods): take over from the hold torque.
      // While the plant still holds none of the blend was applied (realtime: the first commands of a
      // restarted node can come too late for their step), so it begins again with the first command the plant
      // takes.
      if ((s.flags & ntvarm_msg_STATE_HOLD_ACTIVE) != 0u && o_.config.takeover.blend_steps > 0) {
        if (host_.taking_over()) {
          host_.restart_takeover();
        } else {
          begin_takeover(s);
        }
      }
      hold_state_ = &s;
      out = host_.command(s.step, in);
      hold_state_ = nullptr;
      if (!estimate_ok) out.flags |= kStale;
      computed = true;
    }
    last_step_ = s.step;
    const std::int64_t sent_ns = publish_command(s, out);
    // The shadows after the command: their torques are only reported, so they need not delay it.
    if (computed) publish_shadows(s, host_.run_shadows(s.step, in), sent_ns);
    const HostStatus h = host_.status();
    if (host_.events().size() != published_events_ && h.last_event) latest_event_ = h.last_event->text;
    resolve_outcomes(s.step);
    const bool changed = h.switch_count != published_switch_count_ ||
                         h.fallback_active != published_fallback_ ||
                         host_.events().size() != published_events_;
    if (changed) {
      if (h.last_event) spdlog::info("{}: step {}: {}", o_.node_name, s.step, h.last_event->text);
      publish_status(s.step);
    } else if (o_.status_every > 0 && s.step % static_cast<std::uint64_t>(o_.status_every) == 0) {
      publish_status(s.step);
    }
    if (o_.duration > 0.0 && s.sim_time >= o_.duration - 1e-12) finished_ = true;
    if (o_.config.save_state_every > 0 && !o_.save_state.empty() && s.step % o_.config.save_state_every == 0)
      save_state();
  }

  // READY once this side matched the estimator (its estimate writer, and its command reader): the peer that,
  // like this node, starts before the plant. What goes to the plant or the wire is checked by its writer
  // before the first write (wait_for_command_readers here), so READY never waits for a node started after
  // it. The named observers (the recorder, started with this node) have matched every writer they read,
  // so they get the READY status and all that follows.
  void wait_for_peers(const StopFlag& stop) {
    node::PeerMatches matches(participant_);
    matches.need(command_writer_, node::among(o_.command_readers, o_.estimate_writers));
    matches.need(estimate_reader_, node::without(o_.estimate_writers, o_.state_writers));
    matches.wait(o_.node_name, std::chrono::nanoseconds(-1), [&] { return stop.requested(); });
    node::wait_for_observers(
        participant_, {&status_writer_, &node_status_.writer(), &command_writer_, &shadow_writer_},
        observers_, o_.node_name, node::observer_wait(o_.start_timeout, o_.restarted),
        [&] { return stop.requested(); }, failure_announcement());
  }

  node::FailureAnnouncement failure_announcement() {
    return {[this](const std::string& why) { publish_node(ntvarm_msg_NODE_FAILED, why); },
            node_status_.writer()};
  }

  // The state's writer can see us before our command writer has discovered the plant's reader; a command
  // written before that would not reach it. With the readers named, wait for those (an observer's reader,
  // a recorder's, does not count); else for the reader of the node whose state this answers.
  void wait_for_command_readers(const StopFlag& stop) {
    if (o_.command_readers.empty()) {
      const auto source = plant_writer_ ? reader_names_.participant_of(*plant_writer_) : std::nullopt;
      const auto reached = [&] {
        if (!source) return false;
        const auto matched = command_writer_.matched_reader_participants();
        return std::find(matched.begin(), matched.end(), *source) != matched.end();
      };
      // Bounded as short as before: a test may read the commands in another participant than its states'.
      const auto until = Clock::now() + std::chrono::seconds(2);
      while (!reached() && !stop.requested() && Clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (!reached())
        spdlog::warn("{}: the state's sender has no command reader matched; sending anyway", o_.node_name);
      return;
    }
    const auto started = Clock::now();
    auto next_note = started + std::chrono::seconds(2);
    for (;;) {
      const std::vector<std::string> missing =
          node::unreached_nodes(command_writer_, reader_names_, o_.command_readers);
      if (missing.empty() || stop.requested()) return;
      const auto now = Clock::now();
      if (now - started > to_ns(o_.start_timeout)) {
        spdlog::warn("{}: no command reader of '{}' after {} s; sending anyway", o_.node_name,
                     missing.front(), o_.start_timeout);
        return;
      }
      if (now >= next_note) {
        spdlog::info("{}: waiting for the command reader of '{}'", o_.node_name, missing.front());
        next_note = now + std::chrono::seconds(2);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  // The configuration's switches go through the request path (an id of their own, answered in the status
  // like a ControllerSelect), each requested at its step: at_step, or the first state at or after `at`.
  void request_scheduled_switches(const msg::JointState& s) {
    while (next_scheduled_ < o_.config.switches.size()) {
      const ScheduledSwitch& sw = o_.config.switches[next_scheduled_];
      const bool due = sw.at_time ? s.sim_time >= *sw.at_time - 1e-9 * std::max(1.0, std::abs(*sw.at_time))
                                  : sw.at_step <= s.step;
      if (!due) break;
      ++next_scheduled_;
      const std::uint64_t id = kScheduledRequestIds + next_scheduled_;
      requests_.first_time(id);
      submit_switch(sw.controller, sw.at_time ? s.step : sw.at_step, sw.blend_steps, id);
    }
  }

  // The plant holds: this node was started (or restarted) after its predecessor stopped answering. The
  // plant applies its safe-hold torque (SafeHold: gravity of the nominal model minus damping times the
  // velocity, or zero), computed from the true state; the state message carries that state, so the node
  // computes exactly what the plant applied and blends from it to its law.
  void begin_takeover(const msg::JointState& s) {
    const std::uint32_t n = o_.config.takeover.blend_steps;
    spdlog::warn(
        "{}: the plant is in its safe hold at step {}: taking over from its hold torque over {} steps",
        o_.node_name, s.step, n);
    latest_event_ = "take-over from the plant's hold at step " + std::to_string(s.step) + " over " +
                    std::to_string(n) + " steps";
    host_.begin_takeover([this](const ControlInput& in) { return plant_hold_torque(in); }, n);
  }

  Eigen::VectorXd plant_hold_torque(const ControlInput& in) {
    const auto n = static_cast<Eigen::Index>(o_.model.dof());
    if (o_.config.takeover.hold_mode == "zero") return Eigen::VectorXd::Zero(n);
    Eigen::VectorXd q = in.q, qd = in.qd;
    if (hold_state_ != nullptr && hold_state_->q_true._length == static_cast<std::uint32_t>(n) &&
        hold_state_->qd_true._length == static_cast<std::uint32_t>(n) && hold_state_->q_true._buffer &&
        hold_state_->qd_true._buffer) {
      q = tp::view(hold_state_->q_true);
      qd = tp::view(hold_state_->qd_true);
    }
    if (!q.allFinite() || !qd.allFinite()) return {};
    return gravity_torque(o_.model, hold_data_, q) - o_.config.takeover.hold_damping * qd;
  }

  // Returns the command's wall-clock stamp.
  std::int64_t publish_command(const msg::JointState& s, const HostOutput& out) {
    tp::Sample<msg::JointCommand> c;
    c->robot_id = o_.robot_id;
    c->step = s.step;
    c->sequence_number = sequence_++;
    tp::assign_string(c->source, o_.node_name, "source");
    tp::assign_string(c->controller, fit(out.controller, 32), "controller");
    c->source_wall_time_ns = wall_time_ns();
    c->flags = out.flags;
    tp::assign_joints(c->tau, out.tau, "tau");  // finite and of the robot's size: the host guarantees it
    if (publish(command_writer_, c)) ++commands_;
    if (log_) log_->write(s.step, s.sim_time, out.controller, out.flags, out.tau, tp::view(s.q));
    return c->source_wall_time_ns;
  }

  // Stamped like the command of their step.
  void publish_shadows(const msg::JointState& s, const std::vector<ShadowOutput>& shadows,
                       std::int64_t stamp_ns) {
    for (const ShadowOutput& shadow : shadows) {
      if (shadow.tau.size() == 0) continue;
      tp::Sample<msg::JointCommand> sc;
      sc->robot_id = o_.robot_id;
      sc->step = s.step;
      sc->sequence_number = shadow_sequence_++;
      tp::assign_string(sc->source, o_.node_name, "source");
      tp::assign_string(sc->controller, fit(shadow.name, 32), "controller");
      sc->source_wall_time_ns = stamp_ns;
      tp::assign_joints(sc->tau, shadow.tau, "tau");
      if (publish(shadow_writer_, sc)) ++shadow_commands_;
    }
  }

  // Written to a temporary file and renamed, so a node killed while saving leaves the previous save whole.
  void save_state() const {
    const Controller* active = host_.find(host_.status().active);
    const std::string temporary = o_.save_state + ".tmp";
    {
      std::ofstream out(temporary);
      out.precision(17);
      if (active != nullptr) {
        const Eigen::VectorXd state = active->adaptive_state();
        for (Eigen::Index i = 0; i < state.size(); ++i) out << state(i) << '\n';
      }
      if (!out) {
        spdlog::error("{}: cannot write the adaptive state to {}", o_.node_name, temporary);
        return;
      }
    }
    if (std::rename(temporary.c_str(), o_.save_state.c_str()) != 0)
      spdlog::error("{}: cannot rename {} to {}", o_.node_name, temporary, o_.save_state);
  }

  NodeSummary summary() const {
    NodeSummary s;
    s.states = states_;
    s.commands = commands_;
    s.shadow_commands = shadow_commands_;
    s.failed_writes = failed_writes_;
    s.receive_thread_states = receive_thread_states_;
    s.bad_states = bad_states_;
    s.duplicate_states = duplicates_;
    s.other_robot_states = other_robot_;
    s.foreign_states = foreign_;
    s.selects = selects_;
    s.estimates = estimates_;
    s.estimate_timeouts = estimate_timeouts_;
    s.slow_estimates = slow_estimates_;
    s.requests = requests_seen_;
    s.repeated_requests = requests_.repeats();
    s.dropped = dropped_;
    s.timing_dependent = !o_.lockstep || timing_dependent_;
    const HostStatus h = host_.status();
    s.switch_count = h.switch_count;
    s.fallback_active = h.fallback_active;
    s.active = h.active;
    s.last_event = h.last_event ? h.last_event->text : "";
    s.published.add(command_writer_).add(shadow_writer_).add(status_writer_).add(node_status_.writer());
    return s;
  }

  const NodeOptions& o_;
  // Realtime: between this thread and the receive thread answering states; declared before the readers so
  // that it outlives their listeners.
  std::mutex mutex_;
  bool answering_in_receive_thread_ = false;
  std::vector<tp::Sample<msg::JointState>> deferred_states_;  // taken by the receive thread, left to this one
  std::vector<const msg::JointState*> states_at_hand_;  // handle_states' (reused: no allocation per step)
  ControllerHost host_;
  JointwiseTrajectory trajectory_;
  tp::Participant participant_;
  tp::Topic<msg::JointState> state_topic_;
  tp::Topic<msg::JointCommand> command_topic_;
  tp::Topic<msg::JointCommand> shadow_topic_;
  tp::Topic<msg::ControllerSelect> select_topic_;
  tp::Topic<msg::ControllerStatus> status_topic_;
  tp::Topic<msg::ParameterEstimate> estimate_topic_;
  tp::Topic<msg::NodeStatus> node_topic_;
  tp::Reader<msg::JointState> state_reader_;
  tp::Writer<msg::JointCommand> command_writer_;
  tp::Writer<msg::JointCommand> shadow_writer_;
  tp::Reader<msg::ControllerSelect> select_reader_;
  tp::Writer<msg::ControllerStatus> status_writer_;
  tp::Reader<msg::ParameterEstimate> estimate_reader_;
  tp::Reader<msg::NodeStatus> node_reader_;
  NodeStatusWriter node_status_;
  tp::WaitSet waitset_;
  tp::WaitSet estimate_waitset_;
  std::unique_ptr<CommandLog> log_;
  Data hold_data_;                               // for the plant's hold torque at a take-over
  const msg::JointState* hold_state_ = nullptr;  // the state being computed (its true state: the hold's)

  std::optional<std::uint64_t> last_step_, given_up_stamp_;
  std::size_t next_scheduled_ = 0;
  std::optional<std::uint64_t> plant_writer_;  // publication handle of the state writer followed
  std::uint64_t sequence_ = 0, shadow_sequence_ = 0;
  std::uint64_t states_ = 0, commands_ = 0, shadow_commands_ = 0, bad_states_ = 0, duplicates_ = 0;
  std::uint64_t failed_writes_ = 0, receive_thread_states_ = 0;
  std::uint64_t foreign_ = 0, other_robot_ = 0, selects_ = 0, estimates_ = 0, estimate_timeouts_ = 0;
  std::uint64_t last_request_id_ = 0;
  bool last_request_accepted_ = false;
  std::string latest_event_;  // the newest of the host's events and the request outcomes
  std::uint32_t published_switch_count_ = 0;
  bool published_fallback_ = false;
  std::size_t published_events_ = 0;
  bool running_ = false, plant_finished_ = false;
  std::atomic<bool> finished_{false};  // also read by run()'s loop condition, outside mutex_
  std::set<std::string> plant_names_, estimator_names_,
      finished_estimators_;  // nodes of those roles seen on node_status
  std::string plant_lost_;   // why the run ends failed (the plant is gone), empty while it is there
  Clock::time_point next_plant_check_{};
  bool estimates_silent_ = false;
  std::optional<std::uint64_t> silent_since_stamp_, arrived_stamp_;  // arrived_stamp_: newest estimate taken
  std::uint64_t slow_estimates_ = 0;
  std::uint64_t consecutive_timeouts_ = 0;  // lockstep: estimates waited for longer than estimate_timeout
  bool timing_dependent_ = false;
  bool estimator_stop_noted_ = false;
  node::WriterFilter state_filter_, estimate_filter_;
  node::WriterNames reader_names_;
  std::vector<node::Observer> observers_;
  node::RequestLedger<Verdict> requests_;
  std::uint64_t requests_seen_ = 0;
  std::map<std::string, std::uint64_t> dropped_;
  // Last, so that it goes first: a run that failed leaves the states' listener installed, and DDS's receive
  // thread must not call it once the members it uses are destroyed.
  tp::DataListener state_listener_;
};

}  // namespace

NodeSummary run_controller_node(const NodeOptions& options) {
  Node node(options);
  return node.run(StopFlag::process());
}

}  // namespace ntvarm::controller
