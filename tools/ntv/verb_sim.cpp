// ntv sim pause|resume|stop [--robot-id N] [--domain D] [--run-id R] [--timeout S] [--request-id ID]
// Finds the plant of a robot by its NodeStatus, sends it the SimControl request (re-sent until answered; the
// plant acts once per request id and answers every copy) and waits for the PlantStatus whose
// last_request_id is the request's. Exit code 0: answered; 3: no plant or no answer.
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/transport/transport.hpp"
#include "request_client.hpp"
#include "request_target.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {

namespace {

namespace tp = ntvarm::transport;

struct SimOptions {
  std::string command;
  std::uint32_t robot_id = 0;
  RequestOptions request;
};

int run_sim(const SimOptions& o) {
  static const std::map<std::string, msg::SimCommandKind> kinds = {
      {"pause", ntvarm_msg_SIM_PAUSE}, {"resume", ntvarm_msg_SIM_RESUME}, {"stop", ntvarm_msg_SIM_STOP}};
  const auto deadline = std::chrono::steady_clock::now() + o.request.timeout_ns();
  std::optional<RequestTarget> target =
      find_request_target(o.request, {"plant", o.robot_id, {}, o.request.run_id}, "ntv sim");
  if (!target) return 3;
  const std::uint64_t id = target->request_id;
  // Volatile: only statuses written after our reader matched, so a repeated request id gets the node's
  // answer to this copy, not a kept status that answered an earlier one.
  RequestClient<msg::SimControl, msg::PlantStatus> client(target->participant, tp::QosProfile::keep_all());
  tp::Sample<msg::SimControl> c;
  c->robot_id = o.robot_id;
  c->command = kinds.at(o.command);
  c->request_id = id;
  const std::optional<msg::PlantStatus> answer =
      client.ask(c, deadline, [&](const msg::PlantStatus& st) -> std::optional<msg::PlantStatus> {
        if (st.robot_id == o.robot_id && st.last_request_id == id) return st;
        return std::nullopt;
      });
  if (answer) {
    std::printf("answered: request %llu (%s) on robot %u (plant '%s'); step %llu, %s\n",
                static_cast<unsigned long long>(id), o.command.c_str(), o.robot_id, target->peer.name.c_str(),
                static_cast<unsigned long long>(answer->step), answer->paused ? "paused" : "running");
    return 0;
  }
  std::fprintf(stderr, "ntv sim: no answer from plant '%s' to request %llu within %g s\n",
               target->peer.name.c_str(), static_cast<unsigned long long>(id), o.request.timeout);
  return 3;
}

}  // namespace

Run add_sim_verb(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* sub = app.add_subcommand("sim", "pause, resume or stop a robot's plant (at a step boundary)");
  sub->add_option("command", o->command, "pause, resume or stop")
      ->required()
      ->check(CLI::IsMember({"pause", "resume", "stop"}));
  sub->add_option("--robot-id", o->robot_id, "robot id")->capture_default_str();
  add_request_options(*sub, o->request, "plant");
  return [o] { return run_sim(*o); };
}

}  // namespace ntvarm::cli
