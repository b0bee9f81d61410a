// ntv switch NAME [--robot-id N] [--domain D] [--at-step K] [--blend N] [--timeout S]
// Finds the controller node of a robot by its NodeStatus, asks it to switch its active controller (the
// request re-sent until answered; the node acts once per request id), and waits for the ControllerStatus
// that resolves the request (its last_request_id). Exit code 0: accepted; 1: refused; 3: no node or no
// answer.
#include <chrono>
#include <cstdio>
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

struct SwitchOptions {
  std::string controller;
  std::uint32_t robot_id = 0;
  std::uint64_t at_step = 0;
  std::uint32_t blend = 0;
  RequestOptions request;
};

int run_switch(const SwitchOptions& o) {
  const auto deadline = std::chrono::steady_clock::now() + o.request.timeout_ns();
  // The controller of this robot by its announced identity (which also names its run, whose partition the
  // request goes to).
  std::optional<RequestTarget> target =
      find_request_target(o.request, {"controller", o.robot_id, {}, o.request.run_id}, "ntv switch");
  if (!target) return 3;
  const std::uint64_t id = target->request_id;
  // Volatile: only statuses written after our reader matched (the node answers every copy it gets).
  RequestClient<msg::ControllerSelect, msg::ControllerStatus> client(target->participant,
                                                                     tp::QosProfile::keep_all());
  tp::Sample<msg::ControllerSelect> s;
  s->robot_id = o.robot_id;
  tp::assign_string(s->controller, o.controller, "controller");
  s->at_step = o.at_step;
  s->blend_steps = o.blend;
  s->request_id = id;
  struct Answer {
    bool accepted;
    std::string active, event;
  };
  const std::optional<Answer> answer =
      client.ask(s, deadline, [&](const msg::ControllerStatus& st) -> std::optional<Answer> {
        if (st.robot_id != o.robot_id || st.last_request_id != id) return std::nullopt;
        return Answer{static_cast<bool>(st.last_request_accepted), std::string(tp::to_string_view(st.active)),
                      std::string(tp::to_string_view(st.last_event))};
      });
  if (answer) {
    std::printf("%s: request %llu for '%s' on robot %u (controller '%s'); active '%s'; %s\n",
                answer->accepted ? "accepted" : "refused", static_cast<unsigned long long>(id),
                o.controller.c_str(), o.robot_id, target->peer.name.c_str(), answer->active.c_str(),
                answer->event.c_str());
    return answer->accepted ? 0 : 1;
  }
  std::fprintf(stderr, "ntv switch: no answer from controller '%s' to request %llu within %g s\n",
               target->peer.name.c_str(), static_cast<unsigned long long>(id), o.request.timeout);
  return 3;
}

}  // namespace

Run add_switch_verb(CLI::App& app) {
  auto o = std::make_shared<SwitchOptions>();
  CLI::App* sub =
      app.add_subcommand("switch", "switch the active controller of a robot (at a step boundary)");
  sub->add_option("name", o->controller, "name of the hosted controller to activate")->required();
  sub->add_option("--robot-id", o->robot_id, "robot id")->capture_default_str();
  sub->add_option("--at-step", o->at_step, "first step computed by the new controller (0: the next)")
      ->capture_default_str();
  sub->add_option("--blend", o->blend, "steps over which the torque blends into the new controller's")
      ->capture_default_str();
  add_request_options(*sub, o->request, "controller");
  return [o] { return run_switch(*o); };
}

}  // namespace ntvarm::cli
