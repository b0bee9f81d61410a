// A minimal controller process for the plant's tests and bench_loop: PD plus gravity compensation on the
// model, answering every JointState with a JointCommand for the same step. Test switches inject bad commands
// and a crash. The answer path reuses one command sample and allocates nothing in --trivial mode, so
// bench_loop measures the plant rather than this peer.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/node/node_status_writer.hpp"
#include "ntvarm/node/realtime_setup.hpp"
#include "ntvarm/node/stop_flag.hpp"
#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/transport/transport.hpp"

namespace tp = ntvarm::transport;

int main(int argc, char** argv) {
  CLI::App app{"pd_peer: PD + gravity test controller over DDS"};
  std::string robot = "thesis2link", source = "pd_peer";
  unsigned domain = 0;
  std::vector<double> setpoint;
  double kp = 100.0, kd = 20.0, idle_exit = 5.0;
  bool trivial = false;
  std::string bad;
  std::uint64_t exit_after = 0, start_at = 0;
  int rt_priority = 0, cpu = -1;
  app.add_option("--robot", robot);
  app.add_option("--domain", domain)->required();
  app.add_option("--source", source);
  app.add_option("--setpoint", setpoint)->delimiter(',');
  app.add_option("--kp", kp);
  app.add_option("--kd", kd);
  app.add_flag("--trivial", trivial, "answer with zero torque (bench_loop)");
  app.add_option("--bad", bad, "before each good command send a bad one: nan, size, huge, step, source");
  app.add_option("--exit-after", exit_after, "stop answering after this many states and exit");
  bool crash = false;
  app.add_flag("--crash", crash, "with --exit-after: die by SIGKILL instead of exiting (no clean-up at all)");
  app.add_option("--start-at", start_at, "ignore states before this step");
  std::string command_readers;
  app.add_option(
      "--command-readers", command_readers,
      "before answering, wait for the command readers of these nodes (NAME,NAME; by announced name)");
  app.add_option("--idle-exit", idle_exit, "exit after this many seconds without a state");
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority (0: time-shared), as the realtime plant")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", cpu, "bind the process to this CPU (-1: any), as the realtime plant");
  std::string security_dir;
  app.add_option("--security", security_dir,
                 "DDS Security: use the identity --source from this folder (made by `ntv security init`)");
  CLI11_PARSE(app, argc, argv);

  const ntvarm::Model model = ntvarm::load_robot(robot);
  ntvarm::Data data(model);
  const auto n = static_cast<Eigen::Index>(model.dof());
  const Eigen::VectorXd q_set = setpoint.empty()
                                    ? Eigen::VectorXd::Zero(n)
                                    : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(setpoint.data(), n));
  // SCHED_FIFO, a CPU and locked memory for this thread and the DDS threads it starts afterwards, as the
  // realtime plant asks; a refusal is reported and ignored.
  if (const ntvarm::RealtimeGrant grant = ntvarm::enter_realtime(rt_priority, rt_priority > 0, cpu);
      !grant.refused.empty()) {
    std::fprintf(stderr, "pd_peer: running without %s\n", grant.refused.c_str());
  }
  // Announced under its source name, so a plant selecting that source knows it as the expected writer.
  tp::Participant participant(tp::Domain(domain, tp::loopback_config()),
                              tp::node_settings(source, security_dir));
  tp::Topic<ntvarm::msg::JointState> state_topic(participant);
  tp::Topic<ntvarm::msg::JointCommand> command_topic(participant);
  tp::Reader<ntvarm::msg::JointState> states(participant, state_topic, tp::QosProfile::keep_all());
  tp::Writer<ntvarm::msg::JointCommand> commands(participant, command_topic, tp::QosProfile::keep_all());
  tp::Topic<ntvarm::msg::NodeStatus> node_topic(participant);
  ntvarm::NodeStatusWriter node_status(participant, node_topic, source, "controller");
  std::uint64_t failed_status_writes = 0;
  tp::WaitSet waitset(participant);
  waitset.attach(states, 1);
  const ntvarm::StopFlag& stop = ntvarm::StopFlag::process();
  if (!command_readers.empty()) {
    // By identity: a first command written before the named readers matched ours would be lost to them.
    ntvarm::node::WriterNames names(participant);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (
        !ntvarm::node::unreached_nodes(commands, names, ntvarm::node::split_names(command_readers)).empty() &&
        std::chrono::steady_clock::now() < until && !stop.requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  // READY (as a controller) once its endpoints exist and the named readers are matched: a plant or a player
  // waits for it by name.
  node_status.publish(ntvarm_msg_NODE_READY, 0, "answering", failed_status_writes);
  std::uint64_t answered = 0, sequence = 0;
  auto last_state = std::chrono::steady_clock::now();
  bool seen_any = false;
  // The answer, filled once; per state only the step, the torque and the sequence number change.
  tp::Sample<ntvarm::msg::JointCommand> c;
  tp::assign_string(c->source, source, "source");
  tp::assign_string(c->controller, trivial ? "zero" : "pd_gravity", "controller");
  c->source_wall_time_ns = 1;
  tp::assign_joints(c->tau, Eigen::VectorXd::Zero(n), "tau");
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
  const auto answer = [&](const ntvarm::msg::JointState& s, const tp::SampleInfo&) {
    last_state = std::chrono::steady_clock::now();
    seen_any = true;
    if (s.step < start_at || (exit_after && answered >= exit_after)) return;
    const Eigen::Map<const Eigen::VectorXd> q = tp::view(s.q), qd = tp::view(s.qd);
    if (q.size() != n || qd.size() != n) return;
    if (!trivial) tau.noalias() = ntvarm::gravity_torque(model, data, q) + kp * (q_set - q) - kd * qd;
    c->robot_id = s.robot_id;
    c->step = s.step;
    if (!bad.empty()) {
      tp::Sample<ntvarm::msg::JointCommand> b(*c);
      Eigen::VectorXd bad_tau = tau;
      if (bad == "nan") bad_tau(0) = std::numeric_limits<double>::quiet_NaN();
      if (bad == "huge") bad_tau(0) = 1e12;
      if (bad == "size") bad_tau = Eigen::VectorXd::Zero(n + 1);
      if (bad == "step") b->step = s.step + 7;
      if (bad == "source") tp::assign_string(b->source, "rogue", "source");
      // assign_joints refuses NaN; write the buffer directly to put garbage on the wire.
      tp::assign_joints(b->tau, Eigen::VectorXd::Zero(bad_tau.size()), "tau");
      for (Eigen::Index i = 0; i < bad_tau.size(); ++i) b->tau._buffer[i] = bad_tau(i);
      b->sequence_number = sequence++;
      commands.write(b);
    }
    tp::assign_joints(c->tau, tau, "tau");
    c->sequence_number = sequence++;
    commands.write(c);
    ++answered;
  };
  constexpr std::size_t kBatch = 8;  // one state per step; a full batch is followed by another take
  while (!stop.requested()) {
    waitset.wait(std::chrono::milliseconds(100));
    while (states.take_each(answer, kBatch) == kBatch) {
    }
    if (exit_after && answered >= exit_after) {
      if (crash) {
        commands.wait_for_acknowledgments(std::chrono::seconds(1));
        raise(SIGKILL);
      }
      break;
    }
    if (seen_any && std::chrono::steady_clock::now() - last_state > std::chrono::duration<double>(idle_exit))
      break;
  }
  commands.wait_for_acknowledgments(std::chrono::seconds(1));
  node_status.publish(ntvarm_msg_NODE_FINISHED, answered, "finished", failed_status_writes);
  std::printf("%s\n", nlohmann::json({{"answered", answered}}).dump().c_str());
  return 0;
}
