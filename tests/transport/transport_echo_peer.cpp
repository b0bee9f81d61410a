// Peer process of the two-process test: answers each JointState(k) with JointCommand(k), tau = 2 q, as a
// controller node would, then exits 0 after `count` answers (1 on timeout or error).
//   transport_echo_peer <domain id> <state topic> <command topic> <count>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "ntvarm/transport/transport.hpp"

int main(int argc, char** argv) {
  using namespace ntvarm;
  using namespace ntvarm::transport;
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s <domain id> <state topic> <command topic> <count>\n", argv[0]);
    return 2;
  }
  try {
    const auto domain = static_cast<std::uint32_t>(std::stoul(argv[1]));
    const int count = std::stoi(argv[4]);
    Participant participant(domain, loopback_config());
    Topic<msg::JointState> states(participant, argv[2]);
    Topic<msg::JointCommand> commands(participant, argv[3]);
    Reader<msg::JointState> state_reader(participant, states, QosProfile::keep_all());
    Writer<msg::JointCommand> command_writer(participant, commands, QosProfile::keep_all());
    WaitSet waitset(participant);
    waitset.attach(state_reader, 0);

    Sample<msg::JointCommand> command;
    assign_string(command->source, "transport_echo_peer", "source");
    int answered = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (answered < count) {
      if (std::chrono::steady_clock::now() > deadline) {
        std::fprintf(stderr, "transport_echo_peer: timed out after %d answers\n", answered);
        return 1;
      }
      waitset.wait(std::chrono::milliseconds(100));
      state_reader.take_each([&](const msg::JointState& s, const SampleInfo&) {
        command->robot_id = s.robot_id;
        command->step = s.step;
        command->sequence_number = static_cast<std::uint64_t>(answered);
        assign_joints(command->tau, 2.0 * joints_to_vector(s.q, "JointState.q"), "JointCommand.tau");
        command_writer.write(command);
        ++answered;
      });
    }
    // Let the reliable protocol deliver the last answers before the writer goes away.
    if (!command_writer.wait_for_acknowledgments(std::chrono::seconds(2))) {
      std::fprintf(stderr, "transport_echo_peer: last answers not acknowledged\n");
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport_echo_peer: %s\n", e.what());
    return 1;
  }
}
