#pragma once
// `recorder record`: subscribes to every topic of a DDS domain (or those matching a regex) and stores the raw
// serialized samples in MCAP, without decoding them.
//
// Topics are found through discovery (the DCPSPublication built-in topic): its samples name the topic, the
// type and the writer's QoS. For each topic and each QoS class of its writers (reliability, durability,
// partitions) the recorder creates one reader of that class with history keep-all, so a reliable writer never
// loses a sample to the recorder's history. Each writer is recorded through the reader of its own class only
// (a reliable volatile reader also matches a transient-local writer; that would record the writer twice).
// Readers for the default topics of the known types can be created before any writer appears, each in the
// class the ntvarm nodes write it with (reliable; transient-local for the statuses; NodeStatus in the default
// partition), so a node that starts publishing right after discovery loses nothing to the time it takes to
// create a reader, and the reader a node waits for by name (node::Observer) is the one that records it. A
// topic whose type is not an ntvarm::msg type is reported once and skipped.
//
// MCAP layout: one schema per type (name = DDS type name, encoding omgidl, data = the whole ntvarm.idl), one
// channel per topic (message encoding cdr, metadata = the writer's QoS, see channel_qos.hpp), log time =
// receive time (CLOCK_REALTIME ns), publish time = the writer's source timestamp, sequence = per-channel
// count from 0. A chunk is closed once it has been open max_chunk_duration of wall time (the writer's thread
// closes it as soon as it gets the CPU after that) and handed to the kernel in one write(2); each one written
// is logged ("wrote chunk N of FILE: topic=count ..."). A kill -9 keeps every chunk logged as written and
// loses the open one and whatever DDS delivered that the recorder had not yet taken: about the last
// max_chunk_duration (+ batch) on an idle machine, more when the recorder is starved of CPU.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "ntvarm/mcap/compression.hpp"
#include "ntvarm/mcap/records.hpp"
#include "ntvarm/recorder/run_control.hpp"
#include "ntvarm/transport/participant.hpp"

namespace ntvarm::recorder {

struct RecordOptions {
  std::uint32_t domain_id = 0;
  bool loopback = true;  // transport::loopback_config(); false: Cyclone's defaults (CYCLONEDDS_URI)
  transport::ParticipantSettings participant;  // node name announced in discovery, DDS Security (--security)
  std::string output;                    // file path; with splitting, <stem>_001.mcap, <stem>_002.mcap, ...
  std::string topics_regex;              // empty: every topic; else std::regex_match on the topic name
  bool subscribe_default_topics = true;  // readers on the known types' default topics from the start
  mcap::Compression compression = mcap::Compression::kZstd;
  std::chrono::milliseconds max_chunk_duration{1000};
  std::uint64_t split_bytes = 0;  // 0: no split by size
  double split_duration_s = 0.0;  // 0: no split by duration (of log time)
  double duration_s = 0.0;        // 0: until stopped
  // At least this long from one wake-up's takes to the next wait (0: none): samples arriving meanwhile
  // wait in the readers (keep-all), so a busy loop wakes the recorder once per batch instead of once per
  // sample, and their receive times (log times) are later by up to this much.
  std::chrono::milliseconds batch{0};
  bool start_paused = false;
  // Progress and warnings (may be empty); called from the writer's flush thread too, never concurrently.
  std::function<void(const std::string&)> log;
};

struct RecordSummary {
  std::uint64_t messages = 0;
  std::map<std::string, std::uint64_t> messages_per_topic;
  std::uint64_t dropped_while_paused = 0;
  std::vector<std::string> skipped_topics;  // "topic (type)": unknown types
  std::vector<std::string> files;
  double wall_time_s = 0.0;
  // The QoS of the writers recorded per topic, as the channel metadata holds it (qos_to_metadata:
  // reliability, history, depth, durability, partitions): on a topic whose writers are all reliable keep-all,
  // the count recorded must equal the count published.
  std::map<std::string, std::set<mcap::KeyValueMap>> writer_qos;
  /// {"messages", "dropped_while_paused", "wall_time_s", "topics": {topic: count}, "writer_qos": {topic:
  /// [{"reliability": "reliable", "history": "keep_all", ...}, ...]}, "skipped_topics", "files"}
  std::string to_json() const;
};

// Runs until control.stop_requested() or the duration passed. Throws std::runtime_error / DdsError on set-up
// or I/O failure (the file written so far is closed properly first when possible).
RecordSummary record(const RecordOptions& options, RunControl& control);

}  // namespace ntvarm::recorder
