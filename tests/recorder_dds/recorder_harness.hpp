// Runs the recorder with plant_node and ntvarm_pd_peer as child processes on a private domain, and reads
// recordings back, for the recorder's end-to-end tests.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "../support/child_process.hpp"
#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/transport/cdr.hpp"
#include "ntvarm/transport/loopback_config.hpp"
#include "ntvarm/transport/sample.hpp"
#include "ntvarm/transport/topic.hpp"
#include "ntvarm/transport/writer.hpp"

namespace ntvarm::testing {

inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// `bin/recorder args...` with stdout and stderr (its log) in files; exec keeps the pid the recorder's.
inline std::unique_ptr<ChildProcess> start_recorder(const std::vector<std::string>& args,
                                                    const std::string& dir,
                                                    const std::string& name = "recorder") {
  std::string cmd = "exec bin/recorder";
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) about " " + std::string temporaries.
  for (const std::string& a : args) {
    cmd += ' ';
    cmd += shell_quote(a);
  }
  cmd += " 2> ";
  cmd += shell_quote(dir + "/" + name + ".log");
  return std::make_unique<ChildProcess>("/bin/sh", std::vector<std::string>{"-c", cmd},
                                        dir + "/" + name + ".out");
}

// Polls a log file until it holds `text`; false on timeout.
inline bool wait_for_log(const std::string& path, const std::string& text,
                         std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (read_file(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Runs `bin/recorder args...` to completion; returns its exit code, stdout in `out`.
inline int run_recorder(const std::vector<std::string>& args, const std::string& dir, const std::string& name,
                        std::string* out = nullptr,
                        std::chrono::seconds timeout = std::chrono::seconds(120)) {
  auto p = start_recorder(args, dir, name);
  const int rc = p->wait_for(timeout);
  if (out) *out = read_file(dir + "/" + name + ".out");
  return rc;
}

struct LockstepRun {
  std::string dir, recording;
  std::string domain;
  int plant_rc = -1, recorder_rc = -1;
  std::string peer_out;
};

struct RecordedMessage {
  mcap::MessageHeader header;
  std::vector<std::byte> cdr;
};
inline std::vector<RecordedMessage> read_topic(const std::string& path, const std::string& topic);

inline std::uint64_t peer_answered(const std::string& peer_out) {
  std::smatch m;
  return std::regex_search(peer_out, m, std::regex("\"answered\":\\s*([0-9]+)")) ? std::stoull(m[1].str())
                                                                                 : 0;
}

// Starts plant_node and the controller peer, each waiting for the others by identity: the plant for the
// READY of the peer and of the recorder (already running) and for its state writer to have matched both
// their readers; the peer for the plant's and the recorder's command readers before it says READY. So state
// 0 and command 0 reach the recorder and each other, with no pause and no settle delay. (By count, the
// plant's one state reader could be the recorder's before the peer's was matched, or the other way round.)
struct IdentifiedLockstep {
  std::unique_ptr<ChildProcess> plant, peer;
};
inline IdentifiedLockstep start_identified_lockstep(const std::string& dir, const std::string& domain,
                                                    const std::vector<std::string>& plant_args,
                                                    const std::vector<std::string>& peer_args) {
  IdentifiedLockstep h;
  std::vector<std::string> pa{"--domain",
                              domain,
                              "--log-level",
                              "warn",
                              "--name",
                              "plant",
                              "--peers",
                              "pd_peer,recorder",
                              "--state-readers",
                              "pd_peer,recorder",
                              "--command-writers",
                              "pd_peer"};
  pa.insert(pa.end(), plant_args.begin(), plant_args.end());
  h.plant = std::make_unique<ChildProcess>("bin/plant_node", pa, dir + "/plant.out");
  std::vector<std::string> ca{"--domain", domain, "--command-readers", "plant,recorder"};
  ca.insert(ca.end(), peer_args.begin(), peer_args.end());
  h.peer = std::make_unique<ChildProcess>("bin/ntvarm_pd_peer", ca, dir + "/peer.out");
  return h;
}

// A lockstep run recorded in full: recorder first, then the plant and peer (start_identified_lockstep).
// With `require_complete`, a recording that lacks a prefix of the run, or whose peer did not answer every
// state, is the plant start-up race the identity waits are there to prevent: it fails the calling test,
// naming the race, and is not run again (a retry would hide it). A gap anywhere else is returned as is, for
// the test to fail on.
inline LockstepRun record_lockstep_run(const transport::Participant& participant, const std::string& name,
                                       const std::string& duration, bool require_complete = true) {
  LockstepRun r;
  r.dir = scratch_dir(name);
  r.recording = r.dir + "/run.mcap";
  r.domain = std::to_string(participant.domain_id());
  auto recorder = start_recorder({"record", "--domain", r.domain, "--output", r.recording}, r.dir);
  wait_for_log(r.dir + "/recorder.log", "recording domain", std::chrono::seconds(20));
  IdentifiedLockstep h =
      start_identified_lockstep(r.dir, r.domain, {"--duration", duration, "--q0", "0.2,-0.3"},
                                {"--setpoint", "0.7,0.4", "--idle-exit", "2"});
  r.plant_rc = h.plant->wait_for(std::chrono::seconds(240));
  h.peer->wait_for(std::chrono::seconds(10));
  r.peer_out = read_file(r.dir + "/peer.out");
  // The plant waited for its last samples to be acknowledged; the recorder has them.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  recorder->kill(SIGINT);
  r.recorder_rc = recorder->wait_for(std::chrono::seconds(30));
  if (!require_complete || r.plant_rc != 0 || r.recorder_rc != 0) return r;
  const auto states = read_topic(r.recording, "ntvarm/joint_state");
  if (states.empty()) return r;
  const std::uint64_t first = transport::deserialize<msg::JointState>(states.front().cdr)->step;
  if (first != 0 || peer_answered(r.peer_out) != states.size()) {
    ADD_FAILURE() << "plant start-up race: the recording starts at step " << first << ", the peer answered "
                  << peer_answered(r.peer_out) << " of " << states.size() << " recorded states; see "
                  << r.dir;
  }
  return r;
}

inline std::vector<RecordedMessage> read_topic(const std::string& path, const std::string& topic) {
  mcap::Reader reader = mcap::Reader::open(path);
  std::vector<RecordedMessage> out;
  mcap::ReadFilter filter;
  filter.topics = {topic};
  reader.for_each_message(filter, mcap::ReadOrder::kFile, [&](const mcap::MessageView& m) {
    const auto* p = reinterpret_cast<const std::byte*>(m.data.data());
    out.push_back({m.header, std::vector<std::byte>(p, p + m.data.size())});
  });
  return out;
}

}  // namespace ntvarm::testing
