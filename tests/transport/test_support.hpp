#pragma once

// Helpers shared by the transport tests: a participant on this process's private loopback domain, topic names
// no other test process uses, waiting for samples, and one fully populated sample of every message type.

#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "../support/matched_endpoints.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::transport::testing {

inline Participant make_participant() { return Participant(test_domain_id(), loopback_config()); }

// Two test processes that land on the same domain (pid collision modulo 230) still do not share topics.
inline std::string unique_topic(const std::string& base) {
  return "ntvarm_test/" + base + "_" + std::to_string(getpid());
}

// A writer and a reader of T on one topic of a fresh participant, reliable keep-all, with a waitset on the
// reader (token 0): the set-up of the tests that send samples to themselves. ASSERT matched() first.
template <class T>
struct SelfLoop {
  explicit SelfLoop(const std::string& topic_base)
      : participant(make_participant()),
        topic(participant, unique_topic(topic_base)),
        writer(participant, topic, QosProfile::keep_all()),
        reader(participant, topic, QosProfile::keep_all()),
        waitset(participant) {
    waitset.attach(reader, 0);
  }
  bool matched() const {
    return ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(2));
  }

  Participant participant;
  Topic<T> topic;
  Writer<T> writer;
  Reader<T> reader;
  WaitSet waitset;
};

// Takes from reader until `count` valid samples arrived or the timeout passed.
template <class T>
std::vector<Received<T>> take_valid(Reader<T>& reader, WaitSet& waitset, std::size_t count,
                                    std::chrono::milliseconds timeout) {
  std::vector<Received<T>> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (out.size() < count) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    waitset.wait(deadline - now);
    for (Received<T>& r : reader.take()) {
      if (r.info.valid_data) out.push_back(std::move(r));
    }
  }
  return out;
}

// Polls done() until it holds or the timeout passes.
template <class Done>
bool eventually(Done&& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// Vector of n distinct, seed-dependent values.
inline Eigen::VectorXd pattern(int n, double seed) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = seed + 0.25 * i - 1.0 / (i + 3.0);
  return v;
}

// Fills every member with a value other than its zero default (a member lost on the way cannot compare
// equal).
inline void fill(msg::JointState& m, std::uint32_t seed) {
  m.robot_id = seed;
  m.step = 1000 + seed;
  m.sim_time = 1.5 + seed;
  m.source_wall_time_ns = 123456789012345 + seed;
  assign_joints(m.q, pattern(6, 0.1 * seed), "q");
  assign_joints(m.qd, pattern(6, 0.2 * seed), "qd");
  assign_joints(m.q_true, pattern(6, 0.3 * seed), "q_true");
  assign_joints(m.qd_true, pattern(6, 0.4 * seed), "qd_true");
  m.flags = ntvarm_msg_STATE_NOISY | ntvarm_msg_STATE_HOLD_ACTIVE;
}
inline void fill(msg::JointCommand& m, std::uint32_t seed) {
  m.robot_id = seed;
  m.step = 77 + seed;
  m.sequence_number = 88 + seed;
  assign_string(m.source, "controller_node_" + std::to_string(seed), "source");
  assign_string(m.controller, "mrac_6_12", "controller");
  m.source_wall_time_ns = -5 - static_cast<std::int64_t>(seed);
  assign_joints(m.tau, pattern(16, 10.0 * seed), "tau");
  m.flags = ntvarm_msg_COMMAND_BLENDING;
}
inline void fill(msg::Reference& m, std::uint32_t seed) {
  m.robot_id = seed;
  m.step = 5 + seed;
  m.sim_time = 0.01 * seed;
  assign_joints(m.q_d, pattern(2, 1.0 + seed), "q_d");
  assign_joints(m.qd_d, pattern(2, 2.0 + seed), "qd_d");
  assign_joints(m.qdd_d, pattern(2, 3.0 + seed), "qdd_d");
}
inline void fill(msg::ParameterEstimate& m, std::uint32_t seed) {
  m.robot_id = seed;
  m.step = 500 + seed;
  m.sim_time = 0.5 + seed;
  assign_string(m.estimator, "rls_lambda_0.999", "estimator");
  assign_parameters(m.parameters, pattern(160, 0.5 * seed), "parameters");
  m.rank = 4;
  m.residual = 1e-3 * seed;
  m.condition_number = 1e4 + seed;
  m.valid = true;
}
inline void fill(msg::ControllerSelect& m, std::uint32_t seed) {
  m.robot_id = seed;
  assign_string(m.controller, "self_tuning_ct", "controller");
  m.at_step = 2000 + seed;
  m.blend_steps = 50;
  m.request_id = 9 + seed;
}
inline void fill(msg::ControllerStatus& m, std::uint32_t seed) {
  m.robot_id = seed;
  m.step = 3 + seed;
  assign_string(m.active, "self_tuning_ct", "active");
  assign_string(m.previous, "pd_gravity", "previous");
  m.switch_count = 2;
  m.adaptive_state_norm = 3.25 + seed;
  assign_string(m.last_event, std::string(128, 'e'), "last_event");
  m.fallback_active = true;
  m.last_request_id = 9 + seed;
  m.last_request_accepted = true;
}
inline void fill(msg::PlantEvent& m, std::uint32_t seed) {
  m.robot_id = seed;
  m.at_time = 3.0 + seed;
  m.kind = ntvarm_msg_PAYLOAD_CHANGE;
  m.link_index = -1;
  assign_parameters(m.values, pattern(10, 5.0 + seed), "values");
  m.event_id = 42 + seed;
}
inline void fill(msg::PlantStatus& m, std::uint32_t seed) {
  m.robot_id = seed;
  m.step = 10 + seed;
  m.sim_time = 0.02 + seed;
  m.mode = ntvarm_msg_REALTIME;
  m.hold_active = true;
  m.commands_applied = 100 + seed;
  m.rejected_bad_size = 1;
  m.rejected_not_finite = 2;
  m.rejected_out_of_limits = 3;
  m.rejected_wrong_source = 4;
  m.rejected_wrong_step = 5;
  m.late_commands = 6;
  m.deadline_misses = 7;
}
inline void fill(msg::NodeStatus& m, std::uint32_t seed) {
  assign_string(m.node, "estimator_" + std::to_string(seed), "node");
  m.robot_id = seed;
  assign_string(m.role, "estimator", "role");
  m.state = ntvarm_msg_NODE_RUNNING;
  m.step = 12 + seed;
  assign_string(m.detail, "estimating m2, m2*c2x", "detail");
}
inline void fill(msg::SimControl& m, std::uint32_t seed) {
  m.robot_id = seed;
  m.command = ntvarm_msg_SIM_RESUME;
  m.until_step = 5000 + seed;
  m.realtime_factor = 0.5;
  m.request_id = 3 + seed;
}

}  // namespace ntvarm::transport::testing
