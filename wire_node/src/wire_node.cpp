#include "ntvarm/wire/wire_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <unordered_set>

#include "ntvarm/node/node_status_writer.hpp"
#include "ntvarm/node/observers.hpp"
#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/node/peer_matches.hpp"
#include "ntvarm/node/realtime_setup.hpp"
#include "ntvarm/node/request_ledger.hpp"
#include "ntvarm/node/saturating_seconds.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/node/summary_file.hpp"
#include "ntvarm/node/wall_clock.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::wire {

namespace tp = ntvarm::transport;
using Clock = std::chrono::steady_clock;

namespace {

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

std::chrono::nanoseconds seconds_ns(double s) { return node::seconds_to_ns(s); }

std::string fit(const std::string& s, std::size_t bound) {
  return s.size() <= bound ? s : s.substr(0, bound);
}

msg::WireDirection to_message(Direction d) {
  return d == Direction::state ? ntvarm_msg_WIRE_STATE : ntvarm_msg_WIRE_COMMAND;
}

msg::WireDistribution to_message(Distribution d) {
  return d == Distribution::uniform ? ntvarm_msg_WIRE_UNIFORM : ntvarm_msg_WIRE_NORMAL;
}

void fill(msg::WireImpairment& m, const ImpairmentSettings& s) {
  m.delay = s.delay.delay;
  m.jitter = s.delay.jitter;
  m.delay_distribution = to_message(s.delay.distribution);
  m.loss = s.loss;
  m.burst_enter = s.burst.enter;
  m.burst_exit = s.burst.exit;
  m.burst_loss_good = s.burst.loss_good;
  m.burst_loss_bad = s.burst.loss_bad;
  m.duplicate = s.duplicate;
  m.reorder = s.reorder.probability;
  m.reorder_gap = s.reorder.gap;
  m.noise_q = s.noise.q;
  m.noise_qd = s.noise.qd;
  m.noise_distribution = to_message(s.noise.distribution);
  m.rate = s.rate.rate;
  m.rate_burst = s.rate.burst;
}

nlohmann::json counts_json(const RelayCounters& c) {
  return {{"received", c.received},     {"forwarded", c.forwarded},       {"dropped", c.dropped},
          {"duplicated", c.duplicated}, {"reordered", c.reordered},       {"delayed", c.delayed},
          {"noised", c.noised},         {"rate_limited", c.rate_limited}, {"held", c.held},
          {"superseded", c.superseded}, {"ignored", c.ignored},           {"pending", c.pending}};
}

nlohmann::json late_json(const std::vector<RelayStatus::LateRelease>& late) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& l : late) j.push_back({{"step", l.step}, {"late_ms", l.late_us * 1e-3}});
  return j;
}

// The longest a sample can wait in a realtime relay (for the grace period at the end).
double longest_hold(const WireConfig& c, const std::vector<std::unique_ptr<Relay>>& relays) {
  double longest = 0.0;
  for (const auto& r : relays) {
    const ImpairmentSettings& s = r->active();
    longest = std::max(
        longest, s.delay.delay + 4.0 * s.delay.jitter + (s.reorder.probability > 0 ? s.reorder.gap : 0.0));
  }
  return c.mode == Mode::realtime ? longest : 0.0;
}

class WireNode {
 public:
  explicit WireNode(const WireNodeOptions& o)
      : o_(o),
        c_(o.config),
        participant_(tp::node_participant(o.domain_id, o.loopback, {}, o.participant)),
        control_topic_(participant_),
        status_topic_(participant_),
        node_topic_(participant_),
        control_reader_(participant_, control_topic_, tp::QosProfile::keep_all()),
        status_writer_(participant_, status_topic_, tp::QosProfile::latched()),
        node_reader_(participant_, node_topic_, tp::QosProfile::latched(8).across_runs()),
        node_status_(participant_, node_topic_, o.config.name, "wire"),
        waitset_(participant_),
        observers_(node::parse_observers(o.config.observers)) {
    for (const RelaySpec& spec : c_.relays) relays_.push_back(make_relay(participant_, c_, spec));
    for (std::size_t i = 0; i < relays_.size(); ++i) {
      relays_[i]->set_status_hook([this](const Relay& r) { publish_status(r); });
      waitset_.attach(relays_[i]->input(), static_cast<std::int64_t>(i));
    }
    waitset_.attach(control_reader_, kControlToken);
    waitset_.attach(node_reader_, kNodeToken);
  }

  WireSummary run(const StopFlag& stop) {
    const auto started = Clock::now();
    publish_node(ntvarm_msg_NODE_STARTING, "waiting for the nodes behind the wire");
    wait_for_observers(stop);  // before the first status: the named observers get every one
    for (const auto& r : relays_) publish_status(*r);
    for (const auto& r : relays_) {
      spdlog::info("{}: {} {} -> {} ({}, {}): {}", c_.name, to_string(r->spec().direction), r->input_topic(),
                   r->output_topic(), r->spec().type, to_string(c_.mode), r->active().to_text());
    }
    // Reading statuses from the start, so the plant's READY is known as soon as it is written.
    std::optional<node::PeerDirectory> directory;
    if (!c_.plant.empty()) directory.emplace(participant_);
    far_side_ready_ = wait_for_far_side(stop);
    for (const auto& r : relays_) r->open_plant_side();
    wait_for_observers(stop);  // the outputs just opened
    publish_node(ntvarm_msg_NODE_READY, "waiting for the plant");
    wait_for_plant(stop, directory);
    relay_in_receive_thread();
    publish_node(ntvarm_msg_NODE_RUNNING, "relaying");
    std::optional<Clock::time_point> finish_at;
    const std::optional<Clock::time_point> end_of_duration =
        c_.duration > 0.0 ? std::optional(started + seconds_ns(c_.duration)) : std::nullopt;
    auto next_status = Clock::now() + seconds_ns(c_.status_period);
    while (!stop.requested()) {
      ++wakeups_;
      std::unique_lock lock(relays_mutex_);
      const auto now = Clock::now();
      if ((finish_at && now >= *finish_at) || (end_of_duration && now >= *end_of_duration)) break;
      // Lockstep publishes the status from the inputs (every status_every of them), not on a clock: a
      // next_status left in the past would turn the wait into a spin that takes a whole core.
      auto wake = now + std::chrono::milliseconds(100);
      if (c_.mode == Mode::realtime) wake = std::min(wake, next_status);
      if (finish_at) wake = std::min(wake, *finish_at);
      if (end_of_duration) wake = std::min(wake, *end_of_duration);
      for (const auto& r : relays_) {
        if (const auto due = r->next_due()) {
          wake = std::min(
              wake,
              Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::nanoseconds(*due))));
        }
      }
      if (wake > now) {
        lock.unlock();
        waitset_.wait(wake - now);
        lock.lock();
      }
      handle_controls();
      // Taken every round, also after the plant finished: unread node states would keep the wait triggered.
      if (plant_finished() && !finish_at) {
        finish_at = Clock::now() + seconds_ns(0.3 + longest_hold(c_, relays_));
        spdlog::info("{}: the plant finished; relaying what is still on the way", c_.name);
      }
      const std::int64_t t = steady_ns();
      for (const auto& r : relays_) r->take(t);
      const std::int64_t t_release = steady_ns();
      for (const auto& r : relays_) r->release(t_release);
      if (c_.mode == Mode::realtime && Clock::now() >= next_status) {
        for (const auto& r : relays_) publish_status(*r);
        next_status += seconds_ns(c_.status_period);
        if (next_status < Clock::now()) next_status = Clock::now() + seconds_ns(c_.status_period);
      }
    }
    for (const auto& r : relays_) r->set_input_listener({});  // waits for a call in progress
    for (const auto& r : relays_) publish_status(*r);
    publish_node(ntvarm_msg_NODE_FINISHED, "finished");
    status_writer_.wait_for_acknowledgments(std::chrono::milliseconds(500));
    WireSummary s;
    s.node = c_.name;
    s.mode = c_.mode;
    s.seed = c_.seed;
    s.dt = c_.dt;
    s.wall_time_s = std::chrono::duration<double>(Clock::now() - started).count();
    s.far_side_ready = far_side_ready_;
    s.wakeups = wakeups_;
    for (const auto& r : relays_)
      s.relays.push_back({r->spec(), r->input_topic(), r->output_topic(), r->status()});
    for (const auto& r : relays_) r->count_published(s.published);
    s.published.add(status_writer_).add(node_status_.writer());
    return s;
  }

 private:
  static constexpr std::int64_t kControlToken = 1000000;
  static constexpr std::int64_t kNodeToken = 1000001;

  // A relay takes, impairs and writes its inputs in DDS's receive thread, as they arrive, instead of the
  // receive thread waking this one (a wake-up and a switch fewer on each hop of the loop, in realtime and in
  // lockstep alike: a lockstep relay's output is a function of the step, whichever thread computes it). This
  // thread still releases delayed samples at their due time (woken when an arrival queued one), answers
  // controls and publishes the status; relays_mutex_ keeps the two apart.
  void relay_in_receive_thread() {
    for (std::size_t i = 0; i < relays_.size(); ++i) {
      waitset_.detach(static_cast<std::int64_t>(i));
      Relay* relay = relays_[i].get();
      relay->set_input_listener([this, relay] {
        // Nothing may leave a DDS callback; the relays count their failed writes themselves.
        try {
          const std::lock_guard lock(relays_mutex_);
          relay->take(steady_ns());
          if (relay->next_due()) waitset_.wake();
        } catch (const std::exception& e) {
          spdlog::error("{}: relaying {}: {}", c_.name, relay->input_topic(), e.what());
        }
      });
    }
  }

  // The named observers (the run's recorder) matched every writer that exists now and whose topic they read.
  void wait_for_observers(const StopFlag& stop) {
    std::vector<const tp::WriterBase*> writers{&status_writer_, &node_status_.writer()};
    for (const auto& r : relays_) {
      if (r->output() != nullptr) writers.push_back(r->output());
    }
    node::wait_for_observers(participant_, writers, observers_, c_.name,
                             node::observer_wait(c_.start_timeout, o_.restarted),
                             [&] { return stop.requested(); },
                             {[this](const std::string& why) { publish_node(ntvarm_msg_NODE_FAILED, why); },
                              node_status_.writer()});
  }

  // Before the plant side opens: the named nodes behind the wire matched on this side (none named: a
  // count of endpoints of any node, expect_far per required relay). The wire says READY after it, so the
  // plant, which starts once every node is READY, finds the far side there.
  bool wait_for_far_side(const StopFlag& stop) {
    const auto timeout = seconds_ns(c_.start_timeout);
    const auto stopping = [&] {
      handle_controls();
      return stop.requested();
    };
    if (!c_.far_readers.empty() || !c_.far_writers.empty()) {
      node::PeerMatches matches(participant_);
      for (const auto& r : relays_) {
        if (!r->spec().is_required()) continue;
        if (r->spec().direction == Direction::state && r->output() != nullptr) {
          matches.need(*r->output(), c_.far_readers);
        } else if (r->spec().direction == Direction::command) {
          matches.need(r->input(), c_.far_writers);
        }
      }
      const std::vector<std::string> missing = matches.wait(c_.name, timeout, stopping);
      if (!missing.empty() && !stop.requested()) {
        spdlog::warn("{}: no match with {} behind the wire after {} s; opening the plant side anyway",
                     c_.name, missing.front(), c_.start_timeout);
      }
      return missing.empty();
    }
    const auto deadline = Clock::now() + timeout;
    const auto ready = [&] {
      return std::all_of(relays_.begin(), relays_.end(), [&](const auto& r) {
        return !r->spec().is_required() || r->far_side_ready(c_.expect_far);
      });
    };
    while (!ready() && Clock::now() < deadline && !stopping()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!ready()) {
      spdlog::warn(
          "{}: the nodes behind the wire are not all there after {} s; opening the plant side anyway",
          c_.name, c_.start_timeout);
      return false;
    }
    return true;
  }

  // The plant writes state 0 once it is READY (its side matched ours); the wire relays nothing before its
  // own side matched the plant's endpoints too, or a command relayed before its writer knew the plant's
  // reader would be lost. Inputs that came meanwhile wait in the readers.
  void wait_for_plant(const StopFlag& stop, std::optional<node::PeerDirectory>& directory) {
    const auto stopping = [&] {
      handle_controls();
      return stop.requested();
    };
    if (c_.plant.empty()) {
      // Unnamed: the plant is whoever writes the plant-side states; every command output must have matched
      // a reader of each such participant (an observer's reader does not count).
      const auto there = [&] {
        std::vector<std::array<std::uint8_t, 16>> plants;
        for (const auto& r : relays_) {
          if (!r->spec().is_required() || r->spec().direction != Direction::state) continue;
          for (const auto& p : r->input().matched_writer_participants()) plants.push_back(p);
        }
        if (plants.empty()) return false;
        return std::all_of(relays_.begin(), relays_.end(), [&](const auto& r) {
          if (!r->spec().is_required() || r->spec().direction != Direction::command || !r->output())
            return true;
          const auto readers = r->output()->matched_reader_participants();
          return std::all_of(plants.begin(), plants.end(), [&](const auto& p) {
            return std::find(readers.begin(), readers.end(), p) != readers.end();
          });
        });
      };
      const auto until = Clock::now() + seconds_ns(c_.start_timeout);
      while (!there() && !stopping() && Clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      return;
    }
    const std::string& run = o_.participant.run_id;
    auto next_note = Clock::now() + std::chrono::seconds(2);
    directory->wait(
        [&] {
          if (stopping()) return true;
          const bool ready = directory->not_ready({c_.plant}, run).empty();
          if (!ready && Clock::now() >= next_note) {
            spdlog::info("{}: waiting for the plant '{}' to be ready", c_.name, c_.plant);
            next_note = Clock::now() + std::chrono::seconds(2);
          }
          return ready;
        },
        std::chrono::hours(24 * 365));
    if (stop.requested()) return;
    node::PeerMatches matches(participant_);
    for (const auto& r : relays_) {
      if (!r->spec().is_required()) continue;
      if (r->spec().direction == Direction::command && r->output() != nullptr) {
        matches.need(*r->output(), {c_.plant});
      } else if (r->spec().direction == Direction::state) {
        matches.need(r->input(), {c_.plant});
      }
    }
    const std::vector<std::string> missing = matches.wait(c_.name, seconds_ns(c_.start_timeout), stopping);
    if (!missing.empty() && !stop.requested())
      spdlog::warn("{}: no match with {} after {} s; relaying anyway", c_.name, missing.front(),
                   c_.start_timeout);
  }

  bool plant_finished() {
    node_reader_.take_each([&](const msg::NodeStatus& s, const tp::SampleInfo&) {
      if (tp::to_string_view(s.run_id) != o_.participant.run_id) return;  // another run on the domain
      if (tp::to_string_view(s.role) == "plant" && s.state == ntvarm_msg_NODE_FINISHED)
        plant_finished_ = true;
    });
    return plant_finished_;
  }

  void handle_controls() {
    control_reader_.take_each([&](const msg::WireControl& m, const tp::SampleInfo&) {
      const std::string_view node = tp::to_string_view(m.node);
      if (!node.empty() && node != c_.name) return;
      const std::string topic(tp::to_string_view(m.topic));
      const Direction direction =
          m.direction == ntvarm_msg_WIRE_STATE ? Direction::state : Direction::command;
      ChangeRequest request;
      request.request_id = m.request_id;
      request.reset = m.reset;
      request.settings = std::string(tp::to_string_view(m.settings));
      request.at_step = m.at_step;
      // Requesters re-send until they see their answer (a first copy can be lost before this node matched the
      // requester): a repeated id is applied once and answered with the verdict of its first copy, not with
      // whatever the relay did since.
      const bool repeated = !requests_.first_time(m.request_id);
      for (const auto& r : relays_) {
        if (r->spec().topic == topic && r->spec().direction == direction) {
          if (repeated) {
            requests_.count_repeat();
            if (const auto v = requests_.verdict(m.request_id)) publish_status(*r, &*v);
            return;
          }
          spdlog::info("{}: request {} for {}@{}: {}{}{}", c_.name, m.request_id, topic, to_string(direction),
                       m.reset ? "reset, " : "", request.settings,
                       m.at_step ? " at step " + std::to_string(m.at_step) : std::string());
          r->request_change(request);
          return;
        }
      }
      std::string relays;
      for (const auto& r : relays_)
        relays += (relays.empty() ? "" : ", ") + r->spec().topic + "@" + to_string(r->spec().direction);
      spdlog::warn("{}: request {}: no relay for {}@{}", c_.name, m.request_id, topic, to_string(direction));
      publish_refusal(
          topic, direction, m.request_id,
          "refused: no relay for " + topic + "@" + to_string(direction) + " (relays: " + relays + ")");
    });
  }

  struct Verdict {
    std::uint64_t request_id = 0;
    bool accepted = false;
    std::string change;
  };

  // `again`: answering a repeated request with its first verdict.
  void publish_status(const Relay& r, const Verdict* again = nullptr) {
    const RelayStatus st = r.status();
    requests_.decide(st.last_request_id,
                     Verdict{st.last_request_id, st.last_request_accepted, st.last_change});
    tp::Sample<msg::WireStatus> s;
    tp::assign_string(s->node, c_.name, "node");
    tp::assign_string(s->topic, r.spec().topic, "topic");
    s->direction = to_message(r.spec().direction);
    s->relaying = true;
    tp::assign_string(s->input_topic, r.input_topic(), "input_topic");
    tp::assign_string(s->output_topic, r.output_topic(), "output_topic");
    tp::assign_string(s->type_name, r.spec().type, "type_name");
    s->mode = c_.mode == Mode::lockstep ? ntvarm_msg_LOCKSTEP : ntvarm_msg_REALTIME;
    s->step = st.newest_step;
    s->wall_time_ns = wall_time_ns();
    s->received = st.counters.received;
    s->forwarded = st.counters.forwarded;
    s->dropped = st.counters.dropped;
    s->duplicated = st.counters.duplicated;
    s->reordered = st.counters.reordered;
    s->delayed = st.counters.delayed;
    s->noised = st.counters.noised;
    s->rate_limited = st.counters.rate_limited;
    s->held = st.counters.held;
    s->superseded = st.counters.superseded;
    fill(s->active, st.active);
    s->change_count = st.change_count;
    const Verdict v = again ? *again : Verdict{st.last_request_id, st.last_request_accepted, st.last_change};
    s->last_request_id = v.request_id;
    s->last_request_accepted = v.accepted;
    tp::assign_string(s->last_change, fit(v.change, 160), "last_change");
    write_status(s);
  }

  void publish_refusal(const std::string& topic, Direction direction, std::uint64_t request_id,
                       const std::string& why) {
    tp::Sample<msg::WireStatus> s;
    tp::assign_string(s->node, c_.name, "node");
    tp::assign_string(s->topic, fit(topic, 64), "topic");
    s->direction = to_message(direction);
    s->relaying = false;
    s->mode = c_.mode == Mode::lockstep ? ntvarm_msg_LOCKSTEP : ntvarm_msg_REALTIME;
    s->wall_time_ns = wall_time_ns();
    fill(s->active, ImpairmentSettings{});
    requests_.decide(request_id, Verdict{request_id, false, why});
    s->last_request_id = request_id;
    s->last_request_accepted = false;
    tp::assign_string(s->last_change, fit(why, 160), "last_change");
    write_status(s);
  }

  void write_status(const tp::Sample<msg::WireStatus>& s) {
    try {
      status_writer_.write(s);
    } catch (const std::exception& e) {
      spdlog::warn("{}: publishing the wire status failed: {}", c_.name, e.what());
    }
  }

  void publish_node(msg::NodeState state, const std::string& detail) {
    std::uint64_t step = 0;
    for (const auto& r : relays_) step = std::max(step, r->status().newest_step);
    node_status_.publish(state, step, detail, failed_node_status_writes_);
  }

  const WireNodeOptions& o_;
  const WireConfig& c_;
  tp::Participant participant_;
  tp::Topic<msg::WireControl> control_topic_;
  tp::Topic<msg::WireStatus> status_topic_;
  tp::Topic<msg::NodeStatus> node_topic_;
  tp::Reader<msg::WireControl> control_reader_;
  tp::Writer<msg::WireStatus> status_writer_;
  tp::Reader<msg::NodeStatus> node_reader_;
  NodeStatusWriter node_status_;
  std::uint64_t failed_node_status_writes_ =
      0;  // counted and logged, not thrown: the wire outlives its readers
  tp::WaitSet waitset_;
  std::vector<node::Observer> observers_;
  std::mutex relays_mutex_;  // between this thread and the receive thread's relaying
  std::vector<std::unique_ptr<Relay>> relays_;
  bool far_side_ready_ = false, plant_finished_ = false;
  std::uint64_t wakeups_ = 0;
  node::RequestLedger<Verdict> requests_;  // WireControl request ids acted on, with their first verdict
};

}  // namespace

std::string WireSummary::to_json() const {
  nlohmann::json relays_json = nlohmann::json::array();
  for (const RelayReport& r : relays) {
    relays_json.push_back({{"topic", r.spec.topic},
                           {"direction", to_string(r.spec.direction)},
                           {"type", r.spec.type},
                           {"input", r.input_topic},
                           {"output", r.output_topic},
                           {"counts", counts_json(r.status.counters)},
                           {"impairments", r.status.active.to_text()},
                           {"changes", r.status.change_count},
                           {"release_lateness_us",
                            {{"samples", r.status.lateness.samples},
                             {"mean", r.status.lateness.mean_us},
                             {"stddev", r.status.lateness.stddev_us},
                             {"p50", r.status.lateness.p50_us},
                             {"p99", r.status.lateness.p99_us},
                             {"max", r.status.lateness.max_us}}},
                           {"late_releases", late_json(r.status.late_releases)},
                           {"last_change", r.status.last_change}});
  }
  const nlohmann::json j = {{"node", node},
                            {"mode", to_string(mode)},
                            {"seed", seed},
                            {"dt", dt},
                            {"wall_time_s", wall_time_s},
                            {"far_side_ready", far_side_ready},
                            {"wakeups", wakeups},
                            {"fifo_priority", fifo_priority},
                            {"relays", relays_json},
                            {"published", published.by_topic()}};
  return j.dump();
}

WireSummary run_wire_node(const WireNodeOptions& options) {
  // Realtime samples leave at their due time from this thread's timed waits, with no timer slack (see
  // enter_realtime). Before the participant exists, so DDS's receive threads inherit the policy too.
  RealtimeGrant grant;
  if (options.config.mode == Mode::realtime) {
    const int priority = options.config.realtime_priority;
    grant = enter_realtime(priority, priority > 0);
    if (!grant.refused.empty()) spdlog::warn("{}: running without {}", options.config.name, grant.refused);
  }
  WireNode node(options);
  WireSummary summary = node.run(StopFlag::process());
  summary.fifo_priority = grant.fifo_priority;
  if (!options.summary_path.empty()) write_summary_file(options.summary_path, summary.to_json());
  return summary;
}

}  // namespace ntvarm::wire
