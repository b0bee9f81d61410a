#include "ntvarm/recorder/lockstep_replay.hpp"

#include <ctime>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <thread>

#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/mcap/writer.hpp"
#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/node/peer_matches.hpp"
#include "ntvarm/recorder/channel_qos.hpp"
#include "ntvarm/recorder/csv_export.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/recorder/message_fields.hpp"
#include "ntvarm/recorder/run_control.hpp"
#include "ntvarm/transport/cdr.hpp"
#include "ntvarm/transport/loopback_config.hpp"
#include "ntvarm/transport/serialized_writer.hpp"
#include "ntvarm/transport/waitset.hpp"

namespace ntvarm::recorder {

namespace tp = transport;

namespace {

using Clock = std::chrono::steady_clock;

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

std::span<const std::uint8_t> as_u8(const std::vector<std::byte>& v) {
  return {reinterpret_cast<const std::uint8_t*>(v.data()), v.size()};
}

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

// Where the commands go: an MCAP file laid out like a recording, or a CSV of the commands.
class CommandSink {
 public:
  explicit CommandSink(const LockstepReplayOptions& o) {
    if (o.output.ends_with(".csv")) {
      csv_ = std::make_unique<std::ofstream>(o.output);
      if (!*csv_) throw std::runtime_error("play --lockstep: cannot write '" + o.output + "'");
      return;
    }
    mcap_ = std::make_unique<mcap::Writer>(o.output);
    const mcap::Bytes idl = schema_data();
    const std::string enc(kSchemaEncoding), cdr(kMessageEncoding);
    const tp::QosProfile qos = tp::QosProfile::keep_all();
    mcap::KeyValueMap meta = qos_to_metadata(qos);
    meta["type_name"] = msg::MessageTraits<msg::JointState>::type_name;
    state_channel_ = mcap_->add_channel(
        o.state_topic,
        mcap_->add_schema(std::string(msg::MessageTraits<msg::JointState>::type_name), enc, idl), cdr, meta);
    meta["type_name"] = msg::MessageTraits<msg::JointCommand>::type_name;
    command_channel_ = mcap_->add_channel(
        o.command_topic,
        mcap_->add_schema(std::string(msg::MessageTraits<msg::JointCommand>::type_name), enc, idl), cdr,
        meta);
  }
  void state(const std::vector<std::byte>& cdr, std::uint64_t sent_ns) {
    if (mcap_) mcap_->write(state_channel_, state_sequence_++, sent_ns, sent_ns, as_u8(cdr));
  }
  void command(const tp::SerializedSample& s, std::uint64_t receive_ns) {
    if (mcap_) {
      const auto publish = static_cast<std::uint64_t>(std::max<std::int64_t>(s.info.source_timestamp_ns, 0));
      mcap_->write(command_channel_, command_sequence_, receive_ns, publish, as_u8(s.cdr));
    } else {
      const KnownType& type = *find_type(msg::MessageTraits<msg::JointCommand>::type_name);
      const std::vector<Field> fields = decode_fields(type, s.cdr);
      if (command_sequence_ == 0) {
        *csv_ << "receive_time_ns,sequence";
        for (const Field& f : fields) {
          if (!f.sequence) {
            *csv_ << "," << f.name;
          } else {
            for (std::size_t k = 1; k <= f.values.size(); ++k) *csv_ << "," << f.name << k;
          }
        }
        *csv_ << "\n";
      }
      *csv_ << receive_ns << "," << command_sequence_;
      for (const Field& f : fields) {
        for (const std::string& v : f.values) *csv_ << "," << csv_cell(v);
      }
      *csv_ << "\n";
    }
    ++command_sequence_;
  }
  void close() {
    if (mcap_) mcap_->close();
    if (csv_) {
      csv_->flush();
      if (!*csv_) throw std::runtime_error("play --lockstep: writing the CSV failed");
    }
  }

 private:
  std::unique_ptr<mcap::Writer> mcap_;
  std::unique_ptr<std::ofstream> csv_;
  std::uint16_t state_channel_ = 0, command_channel_ = 0;
  std::uint32_t state_sequence_ = 0, command_sequence_ = 0;
};

}  // namespace

LockstepReplaySummary lockstep_replay(const LockstepReplayOptions& o, RunControl& control) {
  if (o.output.empty()) throw std::invalid_argument("play --lockstep: an output file (--output) is needed");
  auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  // The recorded states, in log-time order.
  mcap::Reader reader = mcap::Reader::open(o.input);
  std::vector<std::vector<std::byte>> states;
  std::string why_not;
  reader.for_each_message({}, mcap::ReadOrder::kLogTime, [&](const mcap::MessageView& m) {
    if (m.channel.topic != o.state_topic) return;
    std::string error;
    const KnownType* type = resolve_channel(m.channel, m.schema, error);
    if (type == nullptr || type->name != msg::MessageTraits<msg::JointState>::type_name) {
      why_not = type == nullptr ? error : "topic '" + o.state_topic + "' is not of type JointState";
      return;
    }
    const auto* p = reinterpret_cast<const std::byte*>(m.data.data());
    states.emplace_back(p, p + m.data.size());
  });
  for (const mcap::Issue& i : reader.issues()) log("input @" + std::to_string(i.offset) + ": " + i.message);
  if (states.empty()) {
    throw std::runtime_error("play --lockstep: no JointState on '" + o.state_topic + "' in " + o.input +
                             (why_not.empty() ? "" : " (" + why_not + ")"));
  }

  tp::Participant participant = tp::node_participant(o.domain_id, o.loopback, {}, o.participant);
  const tp::UntypedTopic state_topic(participant, msg::MessageTraits<msg::JointState>::descriptor(),
                                     o.state_topic);
  const tp::UntypedTopic command_topic(participant, msg::MessageTraits<msg::JointCommand>::descriptor(),
                                       o.command_topic);
  tp::SerializedWriter state_writer(participant, state_topic, tp::QosProfile::keep_all());
  tp::SerializedReader command_reader(participant, command_topic, tp::QosProfile::keep_all());
  tp::WaitSet waitset(participant);
  waitset.attach(command_reader, 0);
  // By identity: the controller named, else the one controller that says READY on the bus (in this
  // participant's run); then this side's state writer matched its reader and the command reader its writer.
  std::string controller = o.controller;
  const auto until = Clock::now() + seconds(o.start_timeout_s);
  if (controller.empty()) {
    node::PeerDirectory directory(participant);
    std::vector<std::string> found;
    directory.wait(
        [&] {
          found.clear();
          for (const auto& [key, p] : directory.peers()) {
            if (p.ready() && p.role == "controller" && p.run_id == o.participant.run_id)
              found.push_back(p.name);
          }
          return !found.empty() || control.stop_requested();
        },
        until - Clock::now());
    if (found.empty()) {
      throw std::runtime_error("play --lockstep: no controller said READY within " +
                               std::to_string(o.start_timeout_s) + " s");
    }
    if (found.size() > 1) {
      throw std::runtime_error("play --lockstep: several controllers are ready ('" + found[0] + "', '" +
                               found[1] + "'); name one with --controller");
    }
    controller = found.front();
  }
  node::PeerMatches matches(participant);
  matches.need(state_writer, {controller});
  matches.need(command_reader, {controller});
  const auto missing =
      matches.wait("play --lockstep", std::max(Clock::duration::zero(), until - Clock::now()),
                   [&] { return control.stop_requested(); });
  if (!missing.empty() && !control.stop_requested()) {
    throw std::runtime_error("play --lockstep: no match with " + missing.front() + " within " +
                             std::to_string(o.start_timeout_s) + " s");
  }

  CommandSink sink(o);
  LockstepReplaySummary summary;
  const auto started = Clock::now();
  for (const std::vector<std::byte>& cdr : states) {
    if (control.stop_requested()) break;
    const tp::Sample<msg::JointState> state = tp::deserialize<msg::JointState>(cdr);
    const std::uint64_t sent = realtime_ns();
    state_writer.write_cdr(cdr);
    sink.state(cdr, sent);
    ++summary.states_sent;
    bool answered = false;
    const auto deadline = Clock::now() + seconds(o.step_timeout_s);
    while (!answered && Clock::now() < deadline && !control.stop_requested()) {
      waitset.wait(std::min<Clock::duration>(std::chrono::milliseconds(50), deadline - Clock::now()));
      for (const tp::SerializedSample& s : command_reader.take_serialized()) {
        if (!s.info.valid_data) continue;
        sink.command(s, realtime_ns());
        ++summary.commands_received;
        try {
          const tp::Sample<msg::JointCommand> c = tp::deserialize<msg::JointCommand>(s.cdr);
          if (c->step == state->step && c->robot_id == state->robot_id) answered = true;
        } catch (const std::invalid_argument& e) {
          log(std::string("undecodable command: ") + e.what());
        }
      }
    }
    if (!answered) {
      ++summary.unanswered_steps;
      log("no command for step " + std::to_string(state->step) + " within " +
          std::to_string(o.step_timeout_s) + " s");
    }
  }
  // Late answers still belong in the output.
  for (const tp::SerializedSample& s : command_reader.take_serialized()) {
    if (!s.info.valid_data) continue;
    sink.command(s, realtime_ns());
    ++summary.commands_received;
  }
  sink.close();
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - started).count();
  return summary;
}

}  // namespace ntvarm::recorder
