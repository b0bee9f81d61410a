#include "ntvarm/recorder/record.hpp"

#include <algorithm>
#include <ctime>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <stdexcept>
#include <thread>

#include "ntvarm/mcap/rotating_writer.hpp"
#include "ntvarm/mcap/writer.hpp"
#include "ntvarm/node/node_status_writer.hpp"
#include "ntvarm/node/saturating_seconds.hpp"
#include "ntvarm/recorder/channel_qos.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/recorder/saturating_time.hpp"
#include "ntvarm/transport/loopback_config.hpp"
#include "ntvarm/transport/publication_monitor.hpp"
#include "ntvarm/transport/serialized_reader.hpp"
#include "ntvarm/transport/waitset.hpp"

namespace ntvarm::recorder {

namespace tp = transport;

namespace {

using Clock = std::chrono::steady_clock;
// Samples asked for per take. A take costs in proportion to what it asks for (buffers for that many), while
// a recorder that keeps up usually finds a few samples per wake-up: start small and grow while takes come
// back full.
constexpr std::size_t kMinTakeBatch = 8;
constexpr std::size_t kMaxTakeBatch = 256;
// Samples of writers not yet seen by discovery wait for it (it normally follows within milliseconds); beyond
// this many the oldest are dropped, with a warning.
constexpr std::size_t kMaxPending = 200000;

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

std::span<const std::uint8_t> as_bytes(const std::vector<std::byte>& v) {
  return {reinterpret_cast<const std::uint8_t*>(v.data()), v.size()};
}

// One file, or a series of files when splitting.
class Sink {
 public:
  Sink(const RecordOptions& o, std::function<void(const mcap::ChunkWritten&)> on_chunk_written) {
    mcap::WriterOptions w;
    w.compression = o.compression;
    w.max_chunk_duration = o.max_chunk_duration;
    w.sync = mcap::SyncPolicy::kOnClose;
    w.on_chunk_written = std::move(on_chunk_written);
    if (o.split_bytes > 0 || o.split_duration_s > 0.0) {
      std::string stem = o.output;
      if (stem.size() > 5 && stem.ends_with(".mcap")) stem.resize(stem.size() - 5);
      mcap::RotationOptions r;
      r.max_file_bytes = o.split_bytes;
      r.max_file_duration = seconds_to_ns_saturated(o.split_duration_s);
      rotating_ = std::make_unique<mcap::RotatingWriter>(stem, w, r);
    } else {
      file_ = std::make_unique<mcap::Writer>(o.output, w);
    }
  }
  std::uint16_t add_schema(const std::string& name, std::span<const std::uint8_t> data) {
    const std::string enc(kSchemaEncoding);
    return file_ ? file_->add_schema(name, enc, data) : rotating_->add_schema(name, enc, data);
  }
  std::uint16_t add_channel(const std::string& topic, std::uint16_t schema, const mcap::KeyValueMap& meta) {
    const std::string enc(kMessageEncoding);
    return file_ ? file_->add_channel(topic, schema, enc, meta)
                 : rotating_->add_channel(topic, schema, enc, meta);
  }
  void write(std::uint16_t channel, std::uint32_t seq, std::uint64_t log, std::uint64_t pub,
             std::span<const std::uint8_t> data) {
    if (file_) {
      file_->write(channel, seq, log, pub, data);
    } else {
      rotating_->write(channel, seq, log, pub, data);
    }
  }
  void add_metadata(const mcap::Metadata& m) {
    if (file_) file_->add_metadata(m);  // a split series keeps its metadata out of the rotated files
  }
  void close() {
    if (file_) file_->close();
    if (rotating_) rotating_->close();
  }
  std::vector<std::string> files() const {
    if (file_) return {file_->path()};
    return rotating_->files();
  }

 private:
  std::unique_ptr<mcap::Writer> file_;
  std::unique_ptr<mcap::RotatingWriter> rotating_;
};

// What decides which reader a writer needs; history is always keep-all on the recorder's side.
struct QosClass {
  tp::Reliability reliability;
  tp::Durability durability;
  std::vector<std::string> partitions;
  auto operator<=>(const QosClass&) const = default;
};

QosClass class_of(const tp::QosProfile& q) {
  std::vector<std::string> partitions = q.partitions;
  std::sort(partitions.begin(), partitions.end());
  return {q.reliability, q.durability, partitions};
}

tp::QosProfile reader_qos(const QosClass& c) {
  tp::QosProfile q = tp::QosProfile::keep_all();
  q.reliability = c.reliability;
  q.durability = c.durability;
  q.partitions = c.partitions;
  q.all_runs = true;  // exactly the writers' partitions (the default one included), whatever the run
  return q;
}

std::string describe(const tp::QosProfile& q) {
  const mcap::KeyValueMap m = qos_to_metadata(q);
  std::string s = m.at("reliability") + " " + m.at("history");
  if (q.history == tp::History::keep_last) s += " " + m.at("depth");
  s += " " + m.at("durability");
  if (!q.partitions.empty()) s += " partitions " + m.at("partitions");
  return s;
}

class Recorder {
 public:
  Recorder(const RecordOptions& o, RunControl& control)
      : o_(o),
        control_(control),
        participant_(tp::node_participant(o.domain_id, o.loopback, {}, tp::as_observer(o.participant))),
        monitor_(participant_),
        waitset_(participant_),
        sink_(o, [this](const mcap::ChunkWritten& w) { log(describe_chunk(w)); }),
        node_topic_(participant_),
        node_status_(participant_, node_topic_,
                     o.participant.node_name.empty() ? "recorder" : o.participant.node_name, "recorder") {
    if (!o.topics_regex.empty()) {
      try {
        filter_ = std::regex(o.topics_regex);
      } catch (const std::regex_error& e) {
        throw std::invalid_argument("--topics: invalid regular expression '" + o.topics_regex +
                                    "': " + e.what());
      }
    }
    sink_.add_metadata({"ntvarm.recording",
                        {{"domain_id", std::to_string(o.domain_id)},
                         {"topics_regex", o.topics_regex},
                         {"compression", std::string(mcap::compression_name(o.compression))}}});
    if (o.subscribe_default_topics) {
      // In a run, the loop's topics are in the run's partition.
      std::vector<std::string> run;
      if (!participant_.run_partition().empty()) run.push_back(participant_.run_partition());
      // Each in the class the nodes write it with, so that a node's writer matches the one reader that
      // records it: a node that waits for this recorder's reader by identity (node::Observer) waits for
      // that one, not for a reader of another class whose samples of this writer would not be recorded.
      for (const KnownType& t : known_types()) {
        const std::string topic(t.default_topic);
        if (!wanted(topic)) continue;
        const QosClass c{tp::Reliability::reliable,
                         t.latched ? tp::Durability::transient_local : tp::Durability::volatile_data,
                         t.across_runs ? std::vector<std::string>{} : run};
        ensure_reader(topic, &t, c);
      }
    }
    if (o.start_paused) control_.pause();
  }

  RecordSummary run() {
    const auto started = Clock::now();
    const auto deadline = o_.duration_s > 0.0 ? started + node::seconds_to_ns(o_.duration_s)  // saturated
                                              : Clock::time_point::max();
    log("recording domain " + std::to_string(o_.domain_id) + " to " + o_.output);
    // Its readers of the known topics exist now (others follow their writers' discovery): others can wait
    // for it by identity.
    node_status_.publish(ntvarm_msg_NODE_READY, 0, "recording", failed_status_writes_);
    bool was_paused = control_.paused();
    while (!control_.stop_requested() && Clock::now() < deadline) {
      if (control_.paused() != was_paused) {
        was_paused = control_.paused();
        log(was_paused ? "paused" : "resumed");
      }
      for (const tp::DiscoveredPublication& p : monitor_.take()) on_publication(p);
      const auto timeout = std::min<Clock::duration>(std::chrono::milliseconds(20), deadline - Clock::now());
      bool drained = false;
      for (const std::int64_t token : waitset_.wait(timeout)) {
        if (token >= 0) drain(static_cast<std::size_t>(token));
        drained = drained || token >= 0;
      }
      if (drained && o_.batch.count() > 0)
        std::this_thread::sleep_for(std::min<Clock::duration>(o_.batch, deadline - Clock::now()));
    }
    // Whatever arrived up to the stop is still recorded.
    for (const tp::DiscoveredPublication& p : monitor_.take()) on_publication(p);
    for (std::size_t i = 0; i < readers_.size(); ++i) drain(i);
    sink_.close();
    summary_.files = sink_.files();
    summary_.skipped_topics.assign(skipped_.begin(), skipped_.end());
    summary_.wall_time_s = std::chrono::duration<double>(Clock::now() - started).count();
    node_status_.publish(ntvarm_msg_NODE_FINISHED, 0, "finished", failed_status_writes_);
    return summary_;
  }

 private:
  struct TopicEntry {
    const KnownType* type = nullptr;
    std::unique_ptr<tp::UntypedTopic> topic;
    std::optional<std::uint16_t> channel;
    std::uint32_t next_sequence = 0;
  };
  struct ReaderEntry {
    std::string topic;
    QosClass qos_class;
    std::unique_ptr<tp::SerializedReader> reader;
    std::size_t take_batch = kMinTakeBatch;
    // Its topic's entry and recorded count (std::map nodes: they stay put), so that a sample costs no
    // lookup by name.
    TopicEntry* entry = nullptr;
    std::uint64_t* messages = nullptr;
  };
  struct Publication {
    std::optional<std::size_t> reader;  // the reader that records it; nullopt: not recorded
    tp::QosProfile qos;
  };
  struct Pending {
    std::size_t reader;
    tp::SerializedSample sample;
    std::uint64_t receive_ns;
  };

  // Also called from the writer's flush thread (a chunk written).
  void log(const std::string& line) const {
    if (!o_.log) return;
    const std::lock_guard lock(log_mutex_);
    o_.log(line);
  }

  // What a kill -9 from now on cannot take away: tests and operators compare a recovered file with it.
  static std::string describe_chunk(const mcap::ChunkWritten& w) {
    std::string s = "wrote chunk " + std::to_string(w.chunks) + " of " + w.path + ":";
    for (const auto& [topic, n] : w.messages_per_topic) s += " " + topic + "=" + std::to_string(n);
    return s + " (log time up to " + std::to_string(w.message_end_time) + " ns)";
  }

  bool wanted(const std::string& topic) const { return !filter_ || std::regex_match(topic, *filter_); }

  std::size_t ensure_reader(const std::string& topic, const KnownType* type, const QosClass& c) {
    for (std::size_t i = 0; i < readers_.size(); ++i) {
      if (readers_[i].topic == topic && readers_[i].qos_class == c) return i;
    }
    TopicEntry& t = topics_[topic];
    if (!t.topic) {
      t.type = type;
      t.topic = std::make_unique<tp::UntypedTopic>(participant_, *type->descriptor, topic);
    }
    const tp::QosProfile q = reader_qos(c);
    readers_.push_back({topic, c, std::make_unique<tp::SerializedReader>(participant_, *t.topic, q),
                        kMinTakeBatch, &t, nullptr});
    const std::size_t index = readers_.size() - 1;
    waitset_.attach(*readers_.back().reader, static_cast<std::int64_t>(index));
    log("subscribed '" + topic + "' [" + std::string(type->name) + "] " + describe(q));
    return index;
  }

  // A recorder of a run records that run's partition and the default one (the node statuses of every run),
  // never another run's loop.
  bool in_another_run(const tp::DiscoveredPublication& p) {
    const std::string& run = participant_.run_partition();
    if (run.empty() || p.qos.partitions.empty()) return false;
    if (p.qos.partitions.size() == 1 && p.qos.partitions.front() == run) return false;
    if (skipped_.insert(p.topic_name + " (another run)").second)
      log("skipping a writer on '" + p.topic_name + "' of another run (" + describe(p.qos) + ")");
    return true;
  }

  void on_publication(const tp::DiscoveredPublication& p) {
    if (!p.alive) return;  // keep its owner: samples it wrote may still wait in a reader
    Publication pub{std::nullopt, p.qos};
    if (!p.local && wanted(p.topic_name) && !in_another_run(p)) {
      const KnownType* type = find_type(p.type_name);
      const auto existing = topics_.find(p.topic_name);
      if (type == nullptr) {
        if (skipped_.insert(p.topic_name + " (" + p.type_name + ")").second) {
          log("skipping topic '" + p.topic_name + "': unknown type '" + p.type_name + "'");
        }
      } else if (existing != topics_.end() && existing->second.type != type) {
        if (skipped_.insert(p.topic_name + " (" + p.type_name + ")").second) {
          log("skipping a writer on '" + p.topic_name + "': type '" + p.type_name + "' differs from '" +
              std::string(existing->second.type->name) + "'");
        }
      } else {
        log("writer on '" + p.topic_name + "' [" + p.type_name + "] " + describe(p.qos));
        summary_.writer_qos[p.topic_name].insert(qos_to_metadata(p.qos));
        pub.reader = ensure_reader(p.topic_name, type, class_of(p.qos));
      }
    }
    publications_[p.publication_handle] = pub;
    const auto pending = pending_.find(p.publication_handle);
    if (pending == pending_.end()) return;
    for (Pending& s : pending->second) {
      if (pub.reader == s.reader) write(s.reader, p.publication_handle, s.sample, s.receive_ns);
    }
    pending_count_ -= pending->second.size();
    pending_.erase(pending);
  }

  void drain(std::size_t index) {
    for (;;) {
      std::size_t& ask = readers_[index].take_batch;
      std::vector<tp::SerializedSample>& batch = batch_;  // reused: its byte buffers keep their capacity
      readers_[index].reader->take_serialized(batch, ask);
      const std::uint64_t now = realtime_ns();
      for (tp::SerializedSample& s : batch) {
        if (!s.info.valid_data) continue;
        const std::uint64_t writer = s.info.publication_handle;
        const auto pub = publications_.find(writer);
        if (pub == publications_.end()) {
          if (control_.paused()) {
            ++summary_.dropped_while_paused;  // may count a sample another reader records too (not yet known)
            continue;
          }
          hold(Pending{index, std::move(s), now}, writer);
        } else if (pub->second.reader == index) {
          if (control_.paused()) {
            ++summary_.dropped_while_paused;
          } else {
            write(index, writer, s, now);
          }
        }
      }
      if (batch.size() < ask) {
        if (batch.size() < ask / 4) ask = std::max(kMinTakeBatch, ask / 2);
        return;
      }
      ask = std::min(kMaxTakeBatch, ask * 2);
    }
  }

  void hold(Pending p, std::uint64_t writer) {
    if (pending_count_ >= kMaxPending) {
      log("warning: " + std::to_string(kMaxPending) + " samples from writers not yet discovered; dropping");
      return;
    }
    pending_[writer].push_back(std::move(p));
    ++pending_count_;
  }

  void write(std::size_t index, std::uint64_t writer, const tp::SerializedSample& s,
             std::uint64_t receive_ns) {
    TopicEntry& t = *readers_[index].entry;
    if (!t.channel) {
      const std::string type_name(t.type->name);
      auto schema = schemas_.find(type_name);
      if (schema == schemas_.end()) {
        const mcap::Bytes data = schema_data();
        schema = schemas_.emplace(type_name, sink_.add_schema(type_name, data)).first;
      }
      mcap::KeyValueMap meta = qos_to_metadata(publications_.at(writer).qos);
      meta["type_name"] = type_name;
      t.channel = sink_.add_channel(readers_[index].topic, schema->second, meta);
    }
    const auto publish_ns = static_cast<std::uint64_t>(std::max<std::int64_t>(s.info.source_timestamp_ns, 0));
    sink_.write(*t.channel, t.next_sequence++, receive_ns, publish_ns, as_bytes(s.cdr));
    ++summary_.messages;
    ReaderEntry& r = readers_[index];
    if (r.messages == nullptr) r.messages = &summary_.messages_per_topic[r.topic];  // listed once recorded
    ++*r.messages;
  }

  const RecordOptions& o_;
  RunControl& control_;
  tp::Participant participant_;
  tp::PublicationMonitor monitor_;
  tp::WaitSet waitset_;
  mutable std::mutex log_mutex_;  // before sink_: the writer's thread logs until sink_ is gone
  Sink sink_;
  tp::Topic<msg::NodeStatus> node_topic_;
  NodeStatusWriter node_status_;
  std::uint64_t failed_status_writes_ = 0;
  std::optional<std::regex> filter_;
  std::map<std::string, TopicEntry> topics_;
  std::vector<tp::SerializedSample> batch_;  // drain()'s take buffer
  std::vector<ReaderEntry> readers_;
  std::map<std::uint64_t, Publication> publications_;
  std::map<std::uint64_t, std::vector<Pending>> pending_;
  std::size_t pending_count_ = 0;
  std::map<std::string, std::uint16_t> schemas_;
  std::set<std::string> skipped_;
  RecordSummary summary_;
};

}  // namespace

std::string RecordSummary::to_json() const {
  nlohmann::json j = {{"messages", messages},
                      {"dropped_while_paused", dropped_while_paused},
                      {"wall_time_s", wall_time_s},
                      {"topics", messages_per_topic},
                      {"writer_qos", nlohmann::json::object()},
                      {"skipped_topics", skipped_topics},
                      {"files", files}};
  for (const auto& [topic, qos] : writer_qos) j["writer_qos"][topic] = qos;
  return j.dump();
}

RecordSummary record(const RecordOptions& options, RunControl& control) {
  if (options.output.empty()) throw std::invalid_argument("record: no output file given");
  Recorder recorder(options, control);
  return recorder.run();
}

}  // namespace ntvarm::recorder
