#include "ntvarm/recorder/play.hpp"

#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <stdexcept>
#include <thread>

#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/node/observers.hpp"
#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/recorder/channel_qos.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/recorder/replay_pacer.hpp"
#include "ntvarm/recorder/saturating_time.hpp"
#include "ntvarm/transport/loopback_config.hpp"
#include "ntvarm/transport/serialized_writer.hpp"
#include "read_ahead.hpp"

namespace ntvarm::recorder {

namespace tp = transport;

namespace {

using Clock = std::chrono::steady_clock;

// Keyboard control while stdin is a terminal: raw mode (no echo, no line buffering), restored on exit.
class Keyboard {
 public:
  explicit Keyboard(RunControl& control) : control_(control) {
    if (!isatty(STDIN_FILENO) || tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 1;
    raw.c_cc[VTIME] = 0;
    if (tcsetattr(STDIN_FILENO, TCSANOW, &raw) != 0) return;
    active_ = true;
    thread_ = std::thread([this] { loop(); });
  }
  ~Keyboard() {
    if (!active_) return;
    done_ = true;
    thread_.join();
    tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  Keyboard(const Keyboard&) = delete;
  Keyboard& operator=(const Keyboard&) = delete;

 private:
  void loop() {
    while (!done_) {
      pollfd p{STDIN_FILENO, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char c = 0;
      if (read(STDIN_FILENO, &c, 1) != 1) return;
      if (c == ' ') control_.toggle_pause();
      if (c == 's' || c == 'S') control_.request_step();
      if (c == 'q' || c == 'Q') control_.request_stop();
    }
  }
  RunControl& control_;
  termios saved_{};
  bool active_ = false;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// SCHED_FIFO for the calling thread while it lives (the previous policy is restored). Made before the
// participant, so the DDS threads it starts inherit the policy.
class RealtimeScope {
 public:
  explicit RealtimeScope(int priority) {
    if (priority == 0) return;
    const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
    if (priority < lo || priority > hi) {
      throw std::invalid_argument("play: --realtime-priority must be in " + std::to_string(lo) + ".." +
                                  std::to_string(hi) + " (0: off)");
    }
    saved_policy_ = sched_getscheduler(0);
    sched_getparam(0, &saved_param_);
    sched_param p{};
    p.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      throw std::runtime_error(std::string("play: --realtime-priority: SCHED_FIFO refused (") +
                               std::strerror(errno) + "; it needs CAP_SYS_NICE or an rtprio limit)");
    }
    active_ = true;
  }
  ~RealtimeScope() {
    if (active_) sched_setscheduler(0, saved_policy_, &saved_param_);
  }
  RealtimeScope(const RealtimeScope&) = delete;
  RealtimeScope& operator=(const RealtimeScope&) = delete;

 private:
  bool active_ = false;
  int saved_policy_ = SCHED_OTHER;
  sched_param saved_param_{};
};

// Timer slack for the calling thread while it lives: the default 50 µs is added to every timed wake-up.
class TimerSlackScope {
 public:
  explicit TimerSlackScope(unsigned long slack_ns) {
    saved_ = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
    active_ = saved_ > 0 && prctl(PR_SET_TIMERSLACK, slack_ns, 0, 0, 0) == 0;
  }
  ~TimerSlackScope() {
    if (active_) prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(saved_), 0, 0, 0);
  }
  TimerSlackScope(const TimerSlackScope&) = delete;
  TimerSlackScope& operator=(const TimerSlackScope&) = delete;

 private:
  int saved_ = 0;
  bool active_ = false;
};

struct Output {
  std::string topic;
  std::unique_ptr<tp::UntypedTopic> topic_entity;
  std::unique_ptr<tp::SerializedWriter> writer;
};

// One --wait-for NAME[@REGEX] names a node and the played channels (topics matching REGEX as a whole; every
// one without it) whose writers must have matched a reader of it: a named observer
// (ntvarm/node/observers.hpp).
node::Observer parse_named_reader(const std::string& spec) {
  try {
    return node::parse_observer(spec);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--wait-for: " + std::string(e.what()));
  }
}

// Before the first message, by identity: the writer of each played channel has matched a reader of every
// named node (on the channels its @REGEX selects), never a count any other reader satisfies. A volatile
// channel's writer sends nothing to a reader it has not matched yet, so each channel is checked on its own:
// one channel matched says nothing of the next. Fails naming what is missing at the timeout.
template <class Outputs>
void wait_for_named_readers(const PlayOptions& o, const tp::Participant& participant, Outputs& outputs) {
  std::vector<node::Observer> wanted;
  for (const std::string& spec : o.wait_for) wanted.push_back(parse_named_reader(spec));
  node::WriterNames names(participant);
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(o.wait_for_timeout_s));
  for (;;) {
    std::string missing;
    for (const node::Observer& w : wanted) {
      bool selected = false;
      for (auto& [id, out] : outputs) {
        const std::string& topic = out.writer->topic_name();
        if (!w.reads(topic)) continue;
        selected = true;
        if (node::unreached_nodes(*out.writer, names, {w.node}).empty()) continue;
        missing += (missing.empty() ? "" : ", ") + ("'" + w.node + "' on '" + topic + "'");
      }
      if (!selected) {
        throw std::invalid_argument("--wait-for '" + w.spec + "': no played channel is selected");
      }
    }
    if (missing.empty()) return;
    if (Clock::now() > until) {
      throw std::runtime_error("play: no reader of " + missing + " after " +
                               std::to_string(o.wait_for_timeout_s) + " s (--wait-for)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace

PlaySummary play(const PlayOptions& o, RunControl& control) {
  if (!(o.start_offset_s >= 0.0) || !std::isfinite(o.start_offset_s))
    throw std::invalid_argument("play: --start-offset must be finite and >= 0");
  ReplayPacer pacer(o.rate, o.spin);
  std::optional<std::regex> filter;
  if (!o.topics_regex.empty()) {
    try {
      filter = std::regex(o.topics_regex);
    } catch (const std::regex_error& e) {
      throw std::invalid_argument("--topics: invalid regular expression '" + o.topics_regex +
                                  "': " + e.what());
    }
  }
  auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  mcap::Reader reader = mcap::Reader::open(o.input);
  PlaySummary summary;
  const auto started = Clock::now();
  const RealtimeScope realtime(o.realtime_priority);
  const TimerSlackScope slack(1);
  tp::Participant participant = tp::node_participant(o.domain_id, o.loopback, o.topic_remap, o.participant);

  // One writer per playable channel, created up front so discovery is done before the first message.
  std::map<std::uint16_t, Output> outputs;
  for (const auto& [id, channel] : reader.channels()) {
    if (filter && !std::regex_match(channel.topic, *filter)) continue;
    const auto schema = reader.schemas().find(channel.schema_id);
    std::string error;
    const KnownType* type =
        resolve_channel(channel, schema == reader.schemas().end() ? nullptr : &schema->second, error);
    if (type == nullptr) {
      summary.issues.push_back(error + ": not played");
      log(summary.issues.back());
      continue;
    }
    tp::QosProfile qos;
    try {
      qos = qos_from_metadata(channel.metadata);
    } catch (const std::exception& e) {
      summary.issues.push_back("channel '" + channel.topic + "': " + e.what() + "; playing as reliable");
      log(summary.issues.back());
      qos = tp::QosProfile::reliable();
    }
    Output out;
    out.topic = channel.topic;
    out.topic_entity = std::make_unique<tp::UntypedTopic>(participant, *type->descriptor, channel.topic);
    // A recorded run's partition is that run's; the player plays into its own (or the default partition).
    if (!qos.partitions.empty() &&
        std::all_of(qos.partitions.begin(), qos.partitions.end(),
                    [](const std::string& p) { return p.rfind(tp::kRunPartitionPrefix, 0) == 0; }))
      qos.partitions.clear();
    out.writer = std::make_unique<tp::SerializedWriter>(participant, *out.topic_entity, qos);
    outputs.emplace(id, std::move(out));
  }
  if (!o.wait_for.empty() && !outputs.empty()) wait_for_named_readers(o, participant, outputs);

  Keyboard keyboard(control);
  if (o.start_paused) control.pause();
  mcap::ReadFilter read_filter;
  const mcap::Statistics& stats = reader.statistics();
  // The statistics' start time; a file without a Statistics record still has it from its chunk indexes.
  const bool has_start = stats.message_count > 0 || !reader.chunk_indexes().empty();
  const mcap::Timestamp file_start = has_start ? stats.message_start_time : 0;
  read_filter.start_time = add_saturated(file_start, seconds_to_ns_saturated(o.start_offset_s));
  std::uint64_t bad_messages = 0;
  bool stop = false;
  for (const auto& [id, out] : outputs) read_filter.topics.push_back(out.topic);
  do {
    if (outputs.empty()) break;
    pacer.restart();
    ReadAhead messages(reader, read_filter);
    // A head start of a few chunks (record closes one at least every second, at most 1 MB).
    messages.wait_until_filled(4u << 20);
    while (const std::optional<ReadAhead::Message> m = messages.next()) {
      const auto out = outputs.find(m->channel_id);
      if (out == outputs.end()) continue;
      if (pacer.wait(m->header.log_time, control) == ReplayPacer::Outcome::kStopped) {
        stop = true;
        break;
      }
      try {
        out->second.writer->write_cdr({reinterpret_cast<const std::byte*>(m->data.data()), m->data.size()});
        ++summary.published;
        ++summary.published_per_topic[out->second.topic];
      } catch (const std::invalid_argument& e) {
        if (++bad_messages <= 10) {
          summary.issues.push_back("message " + std::to_string(m->header.sequence) + " on '" +
                                   out->second.topic + "' not played: " + e.what());
          log(summary.issues.back());
        }
      }
    }
    if (!stop) ++summary.passes;
  } while (o.loop && !stop && !control.stop_requested() && summary.published > 0);

  for (auto& [id, out] : outputs) out.writer->wait_for_acknowledgments(std::chrono::seconds(2));
  if (bad_messages > 10) summary.issues.push_back(std::to_string(bad_messages - 10) + " more bad messages");
  for (const mcap::Issue& i : reader.issues()) {
    summary.issues.push_back("file @" + std::to_string(i.offset) + ": " + i.message);
  }
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - started).count();
  return summary;
}

}  // namespace ntvarm::recorder
