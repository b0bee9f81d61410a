// A synthetic recording laid out as `recorder record` writes it, for the tests of play, export and info.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "ntvarm/mcap/writer.hpp"
#include "ntvarm/recorder/channel_qos.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::testing {

namespace tp = transport;
namespace rec = recorder;

inline constexpr mcap::Timestamp kT0 = 1700000000000000000ull;  // log time of the first message

inline std::span<const std::uint8_t> u8(const std::vector<std::byte>& v) {
  return {reinterpret_cast<const std::uint8_t*>(v.data()), v.size()};
}

inline tp::Sample<msg::JointState> state(std::uint64_t step) {
  tp::Sample<msg::JointState> s;
  s->robot_id = 3;
  s->step = step;
  s->sim_time = 1e-3 * static_cast<double>(step);
  tp::assign_joints(s->q, Eigen::Vector2d(0.1 * static_cast<double>(step), -1.0 / 3.0), "q");
  tp::assign_joints(s->qd, Eigen::Vector2d(std::sqrt(2.0), 1e-300), "qd");
  return s;
}

inline tp::Sample<msg::NodeStatus> node_status(int i, const std::string& prefix = "node, \"quoted\" ") {
  tp::Sample<msg::NodeStatus> s;
  tp::assign_string(s->node, prefix + std::to_string(i), "node");
  tp::assign_string(s->role, "plant", "role");
  s->state = ntvarm_msg_NODE_RUNNING;
  return s;
}

struct SyntheticFile {
  std::vector<std::vector<std::byte>> states, statuses, commands;
};

// A recording as `record` writes it: `states` JointStates 1 ms apart (reliable keep-all; state k has step k,
// log time kT0 + k ms), a latched node status every 80 states, and 5 commands on a channel whose schema is
// given by the caller; each status's node name is `status_prefix` and its number.
inline SyntheticFile write_file(const std::string& path,
                                mcap::Compression compression = mcap::Compression::kZstd,
                                const std::string& command_schema_text = std::string(msg::idl_text()),
                                std::uint32_t states = 200,
                                const std::string& status_prefix = "node, \"quoted\" ") {
  SyntheticFile f;
  mcap::WriterOptions o;
  o.compression = compression;
  o.chunk_size = 4096;  // several chunks, so damage hits some and spares others
  mcap::Writer w(path, o);
  const mcap::Bytes idl = rec::schema_data();
  const auto s_state = w.add_schema("ntvarm::msg::JointState", "omgidl", idl);
  const auto s_node = w.add_schema("ntvarm::msg::NodeStatus", "omgidl", idl);
  const mcap::Bytes bad(command_schema_text.begin(), command_schema_text.end());
  const auto s_cmd = w.add_schema("ntvarm::msg::JointCommand", "omgidl", bad);
  const auto c_state =
      w.add_channel("ntvarm/joint_state", s_state, "cdr", rec::qos_to_metadata(tp::QosProfile::keep_all()));
  const auto c_node =
      w.add_channel("ntvarm/node_status", s_node, "cdr", rec::qos_to_metadata(tp::QosProfile::latched()));
  const auto c_cmd =
      w.add_channel("ntvarm/joint_command", s_cmd, "cdr", rec::qos_to_metadata(tp::QosProfile::keep_all()));
  const mcap::Timestamp t0 = kT0;
  for (std::uint32_t k = 0; k < states; ++k) {
    f.states.push_back(tp::serialize(state(k).get()));
    w.write(c_state, k, t0 + k * 1000000ull, t0 + k * 1000000ull - 1000, u8(f.states.back()));
    if (k % 80 == 0) {
      f.statuses.push_back(tp::serialize(node_status(static_cast<int>(k), status_prefix).get()));
      w.write(c_node, k / 80, t0 + k * 1000000ull, t0 + k * 1000000ull, u8(f.statuses.back()));
    }
    if (k < 5) {
      tp::Sample<msg::JointCommand> c;
      c->step = k;
      f.commands.push_back(tp::serialize(c.get()));
      w.write(c_cmd, k, t0 + k * 1000000ull, t0 + k * 1000000ull, u8(f.commands.back()));
    }
  }
  w.close();
  return f;
}

}  // namespace ntvarm::testing
