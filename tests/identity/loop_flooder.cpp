#include "loop_flooder.hpp"

#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "ntvarm/node/peer_directory.hpp"
#include "ntvarm/transport/serialized_reader.hpp"
#include "ntvarm/transport/serialized_writer.hpp"
#include "ntvarm/transport/transport.hpp"

namespace ntvarm::test {

namespace tp = ntvarm::transport;

namespace {

// A step field filled with the bit pattern of a NaN, read as an integer: 9.2e18.
const std::uint64_t kNanStep = std::bit_cast<std::uint64_t>(std::numeric_limits<double>::quiet_NaN());
constexpr double kHuge = 1e300;

template <class Seq>
void fill_all(Seq& seq, double v) {
  for (std::uint32_t i = 0; i < seq._length; ++i) seq._buffer[i] = v;
}

// The copies of one sample: each a different lie.
template <class T, class Mutate>
void flood(const T& original, const tp::Writer<T>& writer, tp::SerializedWriter& raw,
           std::atomic<std::uint64_t>& sent, Mutate mutate) {
  for (int kind = 0; kind < 8; ++kind) {
    tp::Sample<T> copy(original);
    mutate(*copy, kind);
    if (kind == 7) {
      // Truncated: the serialized sample cut in half.
      std::vector<std::byte> cdr = tp::serialize(*copy);
      cdr.resize(cdr.size() / 2);
      try {
        raw.write_cdr(cdr);
        ++sent;
      } catch (const std::exception&) {
      }
      continue;
    }
    if (writer.try_write(copy)) ++sent;
  }
}

}  // namespace

LoopFlooder::LoopFlooder(std::uint32_t domain, std::uint32_t robot_id)
    : thread_([this, domain, robot_id] { run(domain, robot_id); }) {}

LoopFlooder::~LoopFlooder() { stop(); }

FloodCounts LoopFlooder::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  return {seen_.load(), sent_.load()};
}

void LoopFlooder::run(std::uint32_t domain, std::uint32_t robot_id) {
  tp::ParticipantSettings settings;
  settings.node_name = "flooder";
  tp::Participant participant = tp::node_participant(domain, true, {}, settings);
  std::string run;
  {
    node::PeerDirectory peers(participant, false);
    while (!stop_ && run.empty()) {
      peers.wait([&] { return !peers.ready("plant", robot_id).empty(); }, std::chrono::milliseconds(100));
      for (const auto& p : peers.ready("plant", robot_id)) run = p.run_id;
    }
  }
  if (stop_) return;
  run_id_ = run;
  participant.set_run_partition(tp::run_partition(run));
  tp::Topic<msg::JointState> state_topic(participant);
  tp::Topic<msg::JointCommand> command_topic(participant);
  tp::Topic<msg::ParameterEstimate> estimate_topic(participant);
  // Best effort: the flood must never hold up its own readers.
  const tp::QosProfile in = tp::QosProfile::best_effort(256);
  const tp::QosProfile out = tp::QosProfile::reliable(64);
  tp::Reader<msg::JointState> states(participant, state_topic, in);
  tp::Reader<msg::JointCommand> commands(participant, command_topic, in);
  tp::Reader<msg::ParameterEstimate> estimates(participant, estimate_topic, in);
  tp::Writer<msg::JointState> state_writer(participant, state_topic, out);
  tp::Writer<msg::JointCommand> command_writer(participant, command_topic, out);
  tp::Writer<msg::ParameterEstimate> estimate_writer(participant, estimate_topic, out);
  const tp::UntypedTopic raw_state_topic(participant, msg::MessageTraits<msg::JointState>::descriptor(),
                                         state_topic.name());
  const tp::UntypedTopic raw_command_topic(participant, msg::MessageTraits<msg::JointCommand>::descriptor(),
                                           command_topic.name());
  const tp::UntypedTopic raw_estimate_topic(participant, msg::MessageTraits<msg::ParameterEstimate>::descriptor(),
                                            estimate_topic.name());
  tp::SerializedWriter raw_states(participant, raw_state_topic, out);
  tp::SerializedWriter raw_commands(participant, raw_command_topic, out);
  tp::SerializedWriter raw_estimates(participant, raw_estimate_topic, out);
  tp::WaitSet waitset(participant);
  waitset.attach(states, 1);
  waitset.attach(commands, 2);
  waitset.attach(estimates, 3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  while (!stop_) {
    waitset.wait(std::chrono::milliseconds(50));
    states.take_each([&](const msg::JointState& s, const tp::SampleInfo& info) {
      if (!info.valid_data) return;
      ++seen_;
      flood(s, state_writer, raw_states, sent_, [&](msg::JointState& m, int kind) {
        switch (kind) {
          case 0: m.step = kNanStep; break;
          case 1: m.step += 1000000000ULL; break;
          case 2: m.step = m.step > 5 ? m.step - 5 : 0; break;
          case 3: fill_all(m.q, nan); fill_all(m.qd, nan); m.sim_time = nan; break;
          case 4: fill_all(m.q, kHuge); fill_all(m.qd, -kHuge); m.sim_time = kHuge; break;
          case 5: m.q._length = m.q._length > 0 ? 1 : 0; break;  // a vector of the wrong size
          case 6: fill_all(m.q, 0.5); m.step += 1; break;  // plausible: the next step, other values
          default: m.step = kNanStep; break;
        }
      });
    });
    commands.take_each([&](const msg::JointCommand& c, const tp::SampleInfo& info) {
      if (!info.valid_data) return;
      ++seen_;
      flood(c, command_writer, raw_commands, sent_, [&](msg::JointCommand& m, int kind) {
        switch (kind) {
          case 0: m.step = kNanStep; break;
          case 1: m.step += 1000000000ULL; break;
          case 2: m.step = m.step > 5 ? m.step - 5 : 0; break;
          case 3: fill_all(m.tau, nan); break;
          case 4: fill_all(m.tau, kHuge); break;
          case 5: m.tau._length = m.tau._length > 0 ? 1 : 0; break;
          case 6: fill_all(m.tau, 1.0); m.step += 1; break;  // plausible, and of the right source name
          default: break;
        }
      });
    });
    estimates.take_each([&](const msg::ParameterEstimate& e, const tp::SampleInfo& info) {
      if (!info.valid_data) return;
      ++seen_;
      flood(e, estimate_writer, raw_estimates, sent_, [&](msg::ParameterEstimate& m, int kind) {
        switch (kind) {
          case 0: m.step = kNanStep; fill_all(m.parameters, nan); break;
          case 1: m.step += 1000000000ULL; break;
          case 2: m.step = m.step > 5 ? m.step - 5 : 0; break;
          case 3: fill_all(m.parameters, nan); m.step += 10; break;
          case 4: fill_all(m.parameters, kHuge); m.step += 10; break;
          case 5: m.parameters._length = m.parameters._length > 0 ? 1 : 0; m.step += 10; break;
          case 6: fill_all(m.parameters, 3.0); m.step += 10; m.valid = true; break;  // the next stamp, early
          default: break;
        }
      });
    });
  }
}

}  // namespace ntvarm::test
