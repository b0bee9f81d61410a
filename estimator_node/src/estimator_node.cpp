#include "ntvarm/estimator/estimator_node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>

#include "ntvarm/estimation/gradient_estimator.hpp"
#include "ntvarm/estimation/recursive_least_squares.hpp"
#include "ntvarm/estimation/recursive_qr_estimator.hpp"
#include "ntvarm/estimation/self_tuning_estimator.hpp"
#include "ntvarm/estimator/estimate_log.hpp"
#include "ntvarm/estimator/sample_pairing.hpp"
#include "ntvarm/node/node_status_writer.hpp"
#include "ntvarm/node/observers.hpp"
#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/node/peer_matches.hpp"
#include "ntvarm/node/publish_or_count.hpp"
#include "ntvarm/node/saturating_seconds.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::estimator {

namespace tp = ntvarm::transport;

namespace {

std::vector<int> unknown_links_of(const NodeOptions& o) {
  if (!o.unknown_links.empty()) return o.unknown_links;
  return {static_cast<int>(o.model.dof()) - 1};
}

std::unique_ptr<ParameterEstimator> make_estimator(const NodeOptions& o, Eigen::VectorXd initial) {
  // Forgetting acts once per update, i.e. once every `every` samples.
  const double per_update = std::pow(o.lambda, static_cast<double>(o.every));
  if (o.method == "rls") {
    RecursiveLeastSquaresOptions r;
    r.forgetting = per_update;
    r.mode = o.directional ? Forgetting::Directional : Forgetting::Exponential;
    r.excitation_threshold = o.excitation_threshold;
    return std::make_unique<RecursiveLeastSquares>(std::move(initial), r);
  }
  if (o.method == "qr") {
    RecursiveQrOptions r;
    r.forgetting = per_update;
    return std::make_unique<RecursiveQrEstimator>(std::move(initial), r);
  }
  if (o.method == "gradient") {
    GradientEstimatorOptions g;
    g.gain = o.gradient_gain;
    g.dt = o.dt;
    return std::make_unique<GradientEstimator>(std::move(initial), g);
  }
  throw std::invalid_argument("estimator '" + o.method + "': expected rls, qr or gradient");
}

SelfTuningEstimator make_self_tuning(const NodeOptions& o) {
  if (o.every < 1 || o.every > 100000) throw std::invalid_argument("--every must be in [1, 100000]");
  if (!(o.dt > 0.0) || !(o.sigma > 0.0)) throw std::invalid_argument("--dt and --sigma must be positive");
  if (!(o.lambda > 0.0 && o.lambda <= 1.0)) throw std::invalid_argument("--lambda must be in (0, 1]");
  const std::vector<int> links = unknown_links_of(o);
  for (int l : links) {
    if (l < 0 || l >= static_cast<int>(o.model.dof()))
      throw std::invalid_argument("unknown link " + std::to_string(l) + " out of range for " +
                                  std::to_string(o.model.dof()) + " links");
  }
  const int m = static_cast<int>(links.size());
  ParameterSelection selection = o.planar ? ParameterSelection::planar(m) : ParameterSelection::all(m);
  Eigen::VectorXd initial = Eigen::VectorXd::Zero(selection.size());
  if (o.initial_from_model) {
    Eigen::VectorXd full(10 * m);
    const Eigen::VectorXd all = inertial_parameters(o.model);
    for (int i = 0; i < m; ++i) full.segment(10 * i, 10) = all.segment(10 * links[i], 10);
    initial = selection.select(full);
  }
  SelfTuningEstimatorOptions s;
  s.filter = {o.sigma, o.dt, links};
  // The node flushes at every stamp; between two stamps there are at most `every` samples, so this
  // decimation only sizes the row buffer.
  s.decimation = static_cast<int>(o.every);
  s.warmup_samples = o.warmup_samples;
  auto estimator = make_estimator(o, std::move(initial));
  if (o.projection) estimator->set_projection(PhysicalConsistencyProjection(selection));
  return SelfTuningEstimator(o.model, s, std::move(selection), std::move(estimator));
}

tp::QosProfile input_qos(const NodeOptions& o) {
  // Best effort keeps the last 4096 samples: far more than arrive between two takes (50 ms at most).
  return o.best_effort_inputs ? tp::QosProfile::best_effort(4096) : tp::QosProfile::keep_all();
}

class Node {
 public:
  explicit Node(const NodeOptions& o)
      : o_(o),
        estimator_(make_self_tuning(o)),
        pairing_(static_cast<Eigen::Index>(o.model.dof())),
        participant_(
            tp::node_participant(o.domain_id, o.loopback, o.topic_remap, tp::as_observer(o.participant))),
        state_topic_(participant_),
        command_topic_(participant_),
        estimate_topic_(participant_),
        node_topic_(participant_),
        state_reader_(participant_, state_topic_, input_qos(o)),
        command_reader_(participant_, command_topic_, input_qos(o)),
        node_reader_(participant_, node_topic_, tp::QosProfile::latched(8).across_runs()),
        estimate_writer_(participant_, estimate_topic_, participant_.never_blocking()),
        node_status_(participant_, node_topic_, o.node_name, "estimator", o.robot_id),
        waitset_(participant_),
        state_filter_(participant_, o.state_writers),
        command_filter_(participant_, o.command_writers),
        status_names_(participant_) {
    if (o.node_name.empty() || o.node_name.size() > 31)
      throw std::invalid_argument("node name '" + o.node_name + "' must have 1 to 31 characters");
    if (o.source.empty() || o.source.size() > 31)
      throw std::invalid_argument("source '" + o.source + "' must have 1 to 31 characters");
    waitset_.attach(node_reader_, 3);
    if (!o.log_path.empty()) log_.emplace(o.log_path, estimator_.selection().size());
  }

  NodeSummary run(const StopFlag& stop) {
    publish_node(ntvarm_msg_NODE_STARTING, "waiting for its peers");
    wait_for_peers(stop);
    publish_node(ntvarm_msg_NODE_READY, "waiting for states");
    spdlog::info("{}: {} estimator, {} parameters, an estimate every {} steps, commands of '{}'",
                 o_.node_name, o_.method, estimator_.selection().size(), o_.every, o_.source);
    // Here, before the listeners: publishing an estimate (in DDS's receive thread, holding mutex_) must never
    // wait. What arrives meanwhile stays in the readers and is taken below.
    wait_for_estimate_readers(stop);
    {
      // States and commands are taken, paired and estimated from in DDS's receive thread as they arrive (a
      // loop step wakes no thread here); this thread watches for the plant's end.
      const SamplesInReceiveThread listeners(*this);
      std::unique_lock lock(mutex_);
      take_samples();  // those that came before the listeners
      process_ready();
      while (!stop.requested() && !finished_) {
        lock.unlock();
        waitset_.wait(std::chrono::milliseconds(50));
        lock.lock();
        handle_node_status();
        take_samples();
        process_ready();
        if (plant_finished_) {
          take_samples();
          process_ready();
          finished_ = true;
        }
      }
    }
    publish_node(ntvarm_msg_NODE_FINISHED, "finished");
    estimate_writer_.wait_for_acknowledgments(std::chrono::seconds(1));
    node_status_.writer().wait_for_acknowledgments(std::chrono::milliseconds(500));
    return summary();
  }

 private:
  // The state and command readers' listeners for the lifetime of the object; removed (which waits for a call
  // in progress) before the node's mutex may be held again for good.
  struct SamplesInReceiveThread {
    Node& node;
    explicit SamplesInReceiveThread(Node& n) : node(n) {
      node.state_reader_.set_data_listener([&n = node] { n.samples_arrived(); });
      node.command_reader_.set_data_listener([&n = node] { n.samples_arrived(); });
    }
    ~SamplesInReceiveThread() {
      node.state_reader_.set_data_listener({});
      node.command_reader_.set_data_listener({});
    }
  };

  void samples_arrived() {
    // Nothing may leave a DDS callback.
    try {
      const std::lock_guard lock(mutex_);
      if (finished_) return;
      take_samples();
      process_ready();
      if (finished_) waitset_.wake();
    } catch (const std::exception& e) {
      spdlog::error("{}: taking samples: {}", o_.node_name, e.what());
    }
  }

  void publish_node(msg::NodeState state, const std::string& detail) {
    node_status_.publish(state, last_step_.value_or(0), detail, failed_writes_);
  }

  void handle_node_status() {
    node_reader_.take_each([&](const msg::NodeStatus& s, const tp::SampleInfo& info) {
      if (tp::to_string_view(s.run_id) != o_.participant.run_id || !info.valid_data) return;
      // With its peers named, a status counts only from the participant that announces that node.
      if (state_filter_.filtering() &&
          status_names_.node_of(info.publication_handle) != tp::to_string_view(s.node)) {
        ++dropped_["node_status_spoofed"];
        return;
      }
      if (s.robot_id == o_.robot_id && tp::to_string_view(s.role) == "plant" &&
          s.state == ntvarm_msg_NODE_FINISHED) {
        spdlog::info("{}: plant '{}' finished at step {}", o_.node_name, tp::to_string_view(s.node), s.step);
        plant_finished_ = true;
      }
    });
  }

  void take_samples() {
    // States first: a command is sent only after its state, so taking commands second never sees a
    // command whose state is still on its way while a later pair is complete.
    state_reader_.take_each([&](const msg::JointState& s, const tp::SampleInfo& info) {
      if (s.robot_id != o_.robot_id) return;
      if (!state_filter_.accepts(info.publication_handle)) return drop("state_wrong_writer", state_filter_);
      if (beyond_gap(s.step)) return drop("state_step_jump");
      pairing_.offer_state(s.step, tp::view(s.q), tp::view(s.qd));
    });
    command_reader_.take_each([&](const msg::JointCommand& c, const tp::SampleInfo& info) {
      if (c.robot_id != o_.robot_id) return;
      if (!command_filter_.accepts(info.publication_handle))
        return drop("command_wrong_writer", command_filter_);
      if (tp::to_string_view(c.source) != o_.source) {
        ++other_source_;
        return;
      }
      if (beyond_gap(c.step)) return drop("command_step_jump");
      pairing_.offer_command(c.step, tp::view(c.tau));
    });
  }

  void drop(const char* reason) { ++dropped_[reason]; }
  void drop(const char* reason, const node::WriterFilter& filter) {
    if (dropped_[reason]++ == 0 && !filter.refused_writers().empty())
      spdlog::warn("{}: ignoring {} of {}", o_.node_name, reason, filter.refused_writers().back());
  }

  bool beyond_gap(std::uint64_t step) const {
    const std::uint64_t base = pairing_.last_released().value_or(0);
    return step > base && step - base > o_.max_step_gap;
  }

  void process_ready() {
    for (const SamplePair& p : pairing_.take_ready()) {
      if (finished_) return;
      if (!running_) {
        running_ = true;
        first_step_ = p.step;
        // The first stamp: the first multiple of `every` at or after the first step seen.
        next_stamp_ = (p.step + o_.every - 1) / o_.every * o_.every;
        publish_node(ntvarm_msg_NODE_RUNNING, "running from step " + std::to_string(p.step));
      }
      // Stamps whose own pair never came are published with the data before them.
      while (next_stamp_ < p.step) publish_estimate(next_stamp_);
      try {
        estimator_.add_sample(p.q, p.qd, p.tau);
      } catch (const std::invalid_argument& e) {
        if (rejected_++ == 0)
          spdlog::warn("{}: sample of step {} rejected: {}", o_.node_name, p.step, e.what());
      }
      last_step_ = p.step;
      if (p.step == next_stamp_) publish_estimate(p.step);
      // The plant applies steps 0 .. duration/dt - 1; the state after the last one gets an answer the plant
      // never applies, so its pair is not the plant's and is left out (else whether it was paired would
      // depend on whether it came before the plant's FINISHED).
      if (o_.duration > 0.0 && static_cast<double>(p.step + 1) * o_.dt >= o_.duration - 1e-12)
        finished_ = true;
    }
  }

  // READY once this side matched the controller (its command writer and its estimate reader), which starts
  // before the plant as this node does; the states' writer is the plant's or the wire's business.
  void wait_for_peers(const StopFlag& stop) {
    node::PeerMatches matches(participant_);
    matches.need(command_reader_, node::among(o_.command_writers, o_.estimate_readers));
    matches.need(estimate_writer_, node::without(o_.estimate_readers, o_.state_writers));
    matches.wait(o_.node_name, std::chrono::nanoseconds(-1), [&] { return stop.requested(); });
    node::wait_for_observers(
        participant_, {&estimate_writer_, &node_status_.writer()}, node::parse_observers(o_.observers),
        o_.node_name, node::observer_wait(o_.start_timeout, o_.restarted), [&] { return stop.requested(); },
        {[this](const std::string& why) { publish_node(ntvarm_msg_NODE_FAILED, why); },
         node_status_.writer()});
  }

  // The estimate readers of nodes that may start after this one's READY (the state writers among them): a
  // first estimate written before they matched would be lost.
  void wait_for_estimate_readers(const StopFlag& stop) {
    if (o_.estimate_readers.empty()) return;
    const auto deadline = std::chrono::steady_clock::now() + node::seconds_to_ns(o_.start_timeout);
    for (;;) {
      const auto missing = node::unreached_nodes(estimate_writer_, status_names_, o_.estimate_readers);
      if (missing.empty() || stop.requested()) return;
      if (std::chrono::steady_clock::now() > deadline) {
        spdlog::warn("{}: no estimate reader of '{}' after {} s; publishing anyway", o_.node_name,
                     missing.front(), o_.start_timeout);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  void publish_estimate(std::uint64_t stamp) {
    estimator_.flush();
    next_stamp_ = stamp + o_.every;
    const ParameterEstimator& e = estimator_.estimator();
    const int p = static_cast<int>(estimator_.selection().size());
    const bool valid = e.updates() > 0 && e.rank() == p && estimator_.estimate().allFinite();
    tp::Sample<msg::ParameterEstimate> s;
    s->robot_id = o_.robot_id;
    s->step = stamp;
    s->sim_time = static_cast<double>(stamp) * o_.dt;
    tp::assign_string(s->estimator, o_.node_name, "estimator");
    const Eigen::VectorXd parameters = estimator_.parameters();
    if (parameters.allFinite()) tp::assign_parameters(s->parameters, parameters, "parameters");
    s->rank = static_cast<std::uint32_t>(std::max(0, e.rank()));
    s->residual = e.residual();
    s->condition_number = e.condition();
    s->valid = valid && parameters.allFinite();
    if (!publish_or_count(estimate_writer_, s, o_.node_name, failed_writes_)) return;
    ++estimates_;
    if (s->valid) ++valid_estimates_;
    if (log_)
      log_->write(stamp, s->sim_time, s->valid, s->rank, s->residual, s->condition_number,
                  estimator_.estimate());
  }

  NodeSummary summary() const {
    const PairingCounts& c = pairing_.counts();
    NodeSummary s;
    s.states = c.states;
    s.commands = c.commands;
    s.pairs = c.pairs;
    s.other_source_commands = other_source_;
    s.duplicates = c.duplicates;
    s.old = c.old;
    s.bad_size = c.bad_size;
    s.not_finite = c.not_finite;
    s.missing = c.missing;
    s.estimates = estimates_;
    s.failed_writes = failed_writes_;
    s.valid_estimates = valid_estimates_;
    s.rejected_samples = rejected_;
    s.dropped = dropped_;
    s.first_step = first_step_;
    s.last_step = last_step_.value_or(0);
    s.published.add(estimate_writer_).add(node_status_.writer());
    return s;
  }

  const NodeOptions& o_;
  SelfTuningEstimator estimator_;
  SamplePairing pairing_;
  tp::Participant participant_;
  tp::Topic<msg::JointState> state_topic_;
  tp::Topic<msg::JointCommand> command_topic_;
  tp::Topic<msg::ParameterEstimate> estimate_topic_;
  tp::Topic<msg::NodeStatus> node_topic_;
  tp::Reader<msg::JointState> state_reader_;
  tp::Reader<msg::JointCommand> command_reader_;
  tp::Reader<msg::NodeStatus> node_reader_;
  tp::Writer<msg::ParameterEstimate> estimate_writer_;
  NodeStatusWriter node_status_;
  tp::WaitSet waitset_;
  std::optional<EstimateLog> log_;
  // What the receive thread (taking states and commands) and the node's thread share: all that follows.
  std::mutex mutex_;

  std::optional<std::uint64_t> last_step_;
  std::uint64_t next_stamp_ = 0, first_step_ = 0;
  node::WriterFilter state_filter_, command_filter_;
  node::WriterNames status_names_;
  std::map<std::string, std::uint64_t> dropped_;
  std::uint64_t other_source_ = 0, estimates_ = 0, valid_estimates_ = 0, rejected_ = 0, failed_writes_ = 0;
  bool running_ = false, plant_finished_ = false, finished_ = false;
};

}  // namespace

NodeSummary run_estimator_node(const NodeOptions& options) {
  Node node(options);
  return node.run(StopFlag::process());
}

}  // namespace ntvarm::estimator
