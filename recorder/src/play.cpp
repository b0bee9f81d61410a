#include "ntvarm/recorder/play.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <regex>
#include <stdexcept>
#include <thread>

#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/recorder/channel_qos.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/transport/loopback_config.hpp"
#include "ntvarm/transport/serialized_writer.hpp"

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

struct Output {
  std::string topic;
  std::unique_ptr<tp::UntypedTopic> topic_entity;
  std::unique_ptr<tp::SerializedWriter> writer;
};

}  // namespace

PlaySummary play(const PlayOptions& o, RunControl& control) {
  if (!(o.rate >= 0.0)) throw std::invalid_argument("play: --rate must be >= 0");
  if (!(o.start_offset_s >= 0.0)) throw std::invalid_argument("play: --start-offset must be >= 0");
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
  tp::Participant participant = tp::node_participant(o.domain_id, o.loopback, o.topic_remap);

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
    out.writer = std::make_unique<tp::SerializedWriter>(participant, *out.topic_entity, qos);
    outputs.emplace(id, std::move(out));
  }
  if (o.wait_for_readers_s > 0.0) {
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(o.wait_for_readers_s));
    for (auto& [id, out] : outputs) {
      const auto left = std::max<Clock::duration>(Clock::duration::zero(), until - Clock::now());
      out.writer->wait_for_readers(1, left);
    }
  }

  Keyboard keyboard(control);
  if (o.start_paused) control.pause();
  mcap::ReadFilter read_filter;
  const mcap::Statistics& stats = reader.statistics();
  const mcap::Timestamp file_start = stats.message_count > 0 ? stats.message_start_time : 0;
  read_filter.start_time = file_start + static_cast<mcap::Timestamp>(o.start_offset_s * 1e9);
  std::uint64_t bad_messages = 0;
  bool stop = false;
  do {
    std::optional<mcap::Timestamp> first_log;
    Clock::time_point base = Clock::now();
    reader.for_each_message(read_filter, mcap::ReadOrder::kLogTime, [&](const mcap::MessageView& m) {
      if (stop) return;
      const auto out = outputs.find(m.channel.id);
      if (out == outputs.end()) return;
      if (!first_log) {
        first_log = m.header.log_time;
        base = Clock::now();
      }
      const double offset_s =
          static_cast<double>(m.header.log_time - std::min(m.header.log_time, *first_log)) * 1e-9;
      auto due = [&] {
        return o.rate > 0.0 ? base + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(offset_s / o.rate))
                            : Clock::now();
      };
      // Wait for the message's time, holding while paused; a step publishes it at once.
      bool stepped = false;
      while (!control.stop_requested()) {
        if (control.paused()) {
          if (control.take_step()) {
            stepped = true;
            break;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          continue;
        }
        if (o.rate == 0.0) break;
        const auto now = Clock::now();
        const auto when = due();
        if (now >= when) break;
        std::this_thread::sleep_for(std::min<Clock::duration>(when - now, std::chrono::milliseconds(20)));
      }
      if (control.stop_requested()) {
        stop = true;
        return;
      }
      if (stepped || o.rate > 0.0) {
        // After a pause or a step, keep the recorded gaps from this message on rather than catch up.
        const auto now = Clock::now();
        if (now > due() + std::chrono::milliseconds(50) || stepped) {
          base = now - std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(o.rate > 0.0 ? offset_s / o.rate : 0.0));
        }
      }
      try {
        out->second.writer->write_cdr({reinterpret_cast<const std::byte*>(m.data.data()), m.data.size()});
        ++summary.published;
        ++summary.published_per_topic[out->second.topic];
      } catch (const std::invalid_argument& e) {
        if (++bad_messages <= 10) {
          summary.issues.push_back("message " + std::to_string(m.header.sequence) + " on '" +
                                   m.channel.topic + "' not played: " + e.what());
          log(summary.issues.back());
        }
      }
    });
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
