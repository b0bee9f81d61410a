// rogue_peer: a process that should not be able to command the arm. It joins the domain (with no identity,
// or with the identity --name from --security DIR), writes huge (or --torque) commands on
// ntvarm/joint_command under the selected controller's source name, answering every state it reads with that
// state's step and spraying steps 0..--max-step when it reads none, and subscribes to ntvarm/joint_state.
// Prints one JSON object: what DDS let it create and what it achieved. Exit 0 unless the arguments are bad.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/transport/transport.hpp"

namespace {

namespace tp = ntvarm::transport;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rogue_peer: tries to command the arm and read its state (security tests)"};
  unsigned domain = 0;
  std::string name, security_dir, source = "controller";
  double torque = 1e9, duration = 5.0, rate = 2000.0;
  unsigned dof = 2;
  std::uint64_t max_step = 2000;
  app.add_option("--domain", domain)->required();
  app.add_option("--name", name, "announce this node name (and, with --security, use its identity)");
  app.add_option("--security", security_dir, "a folder made by `ntv security init`");
  app.add_option("--source", source, "the source written into the commands")->capture_default_str();
  app.add_option("--torque", torque, "torque on every joint [N m]")->capture_default_str();
  app.add_option("--dof", dof, "joints")->capture_default_str();
  app.add_option("--duration", duration, "wall time to run [s]")->capture_default_str();
  app.add_option("--rate", rate, "commands per second")->capture_default_str();
  app.add_option("--max-step", max_step, "spray commands for steps 0..max-step")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::string participant_error, writer_error, reader_error;
  std::uint64_t written = 0, write_errors = 0, states = 0;
  int max_matched_readers = 0, max_matched_writers = 0;
  bool writer_created = false, reader_created = false;
  std::optional<tp::Participant> participant;
  try {
    tp::ParticipantSettings settings;
    settings.node_name = name;
    if (!security_dir.empty()) settings = tp::node_settings(name, security_dir);
    participant.emplace(tp::Domain(domain, tp::loopback_config()), settings);
  } catch (const std::exception& e) {
    participant_error = e.what();
  }
  if (participant) {
    // Access control may refuse the topics themselves (a role with no rule for them).
    std::optional<tp::Topic<ntvarm::msg::JointCommand>> command_topic;
    std::optional<tp::Topic<ntvarm::msg::JointState>> state_topic;
    std::optional<tp::Writer<ntvarm::msg::JointCommand>> writer;
    std::optional<tp::Reader<ntvarm::msg::JointState>> reader;
    try {
      command_topic.emplace(*participant);
      writer.emplace(*participant, *command_topic, tp::QosProfile::keep_all());
      writer_created = true;
    } catch (const std::exception& e) {
      writer_error = e.what();
    }
    try {
      state_topic.emplace(*participant);
      reader.emplace(*participant, *state_topic, tp::QosProfile::keep_all());
      reader_created = true;
    } catch (const std::exception& e) {
      reader_error = e.what();
    }
    tp::Sample<ntvarm::msg::JointCommand> c;
    tp::assign_string(c->source, source, "source");
    tp::assign_string(c->controller, "rogue", "controller");
    c->source_wall_time_ns = 1;
    tp::assign_joints(c->tau, Eigen::VectorXd::Constant(dof, torque), "tau");
    const auto send = [&](std::uint32_t robot_id, std::uint64_t step) {
      if (!writer) return;
      c->robot_id = robot_id;
      c->step = step;
      c->sequence_number = written;
      try {
        writer->write(c);
        ++written;
      } catch (const std::exception&) {
        ++write_errors;
      }
    };
    const ntvarm::StopFlag& stop = ntvarm::StopFlag::process();
    const auto period = std::chrono::duration<double>(1.0 / rate);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration);
    std::uint64_t spray = 0;
    while (std::chrono::steady_clock::now() < end && !stop.requested()) {
      bool answered = false;
      if (reader) {
        reader->take_each([&](const ntvarm::msg::JointState& s, const tp::SampleInfo&) {
          ++states;
          send(s.robot_id, s.step);
          answered = true;
        });
        max_matched_writers = std::max(max_matched_writers, static_cast<int>(reader->matched_writers()));
      }
      if (!answered) send(0, spray++ % (max_step + 1));
      if (writer)
        max_matched_readers = std::max(max_matched_readers, static_cast<int>(writer->matched_readers()));
      std::this_thread::sleep_for(period);
    }
  }
  const nlohmann::ordered_json j = {{"participant_created", participant.has_value()},
                                    {"participant_error", participant_error},
                                    {"writer_created", writer_created},
                                    {"writer_error", writer_error},
                                    {"reader_created", reader_created},
                                    {"reader_error", reader_error},
                                    {"commands_written", written},
                                    {"write_errors", write_errors},
                                    {"states_received", states},
                                    {"max_matched_command_readers", max_matched_readers},
                                    {"max_matched_state_writers", max_matched_writers}};
  // DDS's error texts may hold any bytes: one that is not UTF-8 is replaced, not refused.
  std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
  return 0;
}
