#pragma once
// `recorder play`: publishes the messages of an MCAP file on a DDS domain with their recorded types (by
// schema name) and QoS (from the channel metadata), in log-time order.
//
// Timing (replay_pacer.hpp): rate 1 reproduces the recorded log-time gaps, rate X divides them by X, rate 0
// publishes as fast as possible. On a loaded machine the player is an ordinary time-shared process woken by a
// timer; realtime_priority (SCHED_FIFO) and spin (busy-wait before each deadline) make it wake on time. The
// messages are read and decompressed ahead on a background thread, so loading a chunk never delays one.
// Pause/resume/step come from a RunControl (signals, see run_control.hpp; keyboard on a TTY: space =
// pause/resume, s = step one message while paused, q = quit). A channel that cannot be decoded (unknown type,
// bad schema, other encoding) is reported and skipped; a message whose bytes are not a valid sample is
// reported and skipped; everything else is still played.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ntvarm/recorder/run_control.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/topic_remap.hpp"

namespace ntvarm::recorder {

struct PlayOptions {
  std::uint32_t domain_id = 0;
  bool loopback = true;
  transport::ParticipantSettings participant;  // node name announced in discovery, DDS Security (--security)
  transport::TopicRemap topic_remap;           // --remap FROM=TO rules applied to every topic the node makes
  std::string input;
  double rate = 1.0;          // >= 0; 0: as fast as possible
  bool loop = false;          // start over at the end until stopped
  double start_offset_s = 0;  // skip the first S seconds of log time
  std::string topics_regex;   // empty: every topic
  bool start_paused = false;
  // Before the first message: wait (up to wait_for_timeout_s, then fail) until the writer of every played
  // channel matched a reader of each of these nodes (by the name its participant announces); "NAME@REGEX":
  // only on the channels whose topic REGEX matches. Empty: the first message goes out at once.
  std::vector<std::string> wait_for;
  double wait_for_timeout_s = 30.0;
  // 1..99: run the player (and the DDS threads it starts) under SCHED_FIFO at this priority; 0: normal.
  int realtime_priority = 0;
  std::chrono::microseconds spin{0};  // busy-wait this long before each message's time (see ReplayPacer)
  std::function<void(const std::string&)> log;
};

struct PlaySummary {
  std::uint64_t published = 0;
  std::map<std::string, std::uint64_t> published_per_topic;
  std::uint64_t passes = 0;         // complete passes over the file
  std::vector<std::string> issues;  // skipped channels, undecodable messages, damage found in the file
  double wall_time_s = 0.0;
};

// Throws std::runtime_error when the file cannot be opened or is not MCAP or SCHED_FIFO is not permitted,
// std::invalid_argument for bad options.
PlaySummary play(const PlayOptions& options, RunControl& control);

}  // namespace ntvarm::recorder
