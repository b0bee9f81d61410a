#include "ntvarm/viz/viz_node.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "ntvarm/controller/node_config.hpp"
#include "ntvarm/io/robots.hpp"
#include "ntvarm/msg/idl_text.hpp"
#include "ntvarm/recorder/saturating_time.hpp"
#include "ntvarm/transport/cdr.hpp"
#include "ntvarm/viz/bridge.hpp"
#include "ntvarm/viz/bus_observer.hpp"
#include "ntvarm/viz/control_requests.hpp"
#include "ntvarm/viz/frame_transforms.hpp"
#include "ntvarm/viz/robot_description.hpp"
#include "ntvarm/viz/run_finder.hpp"
#include "ntvarm/viz/static_files.hpp"
#include "ntvarm/viz/tracking_error.hpp"

namespace ntvarm::viz {

namespace tp = transport;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

std::span<const std::uint8_t> bytes_of(const std::vector<std::byte>& v) {
  return {reinterpret_cast<const std::uint8_t*>(v.data()), v.size()};
}
std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

class ServerSink : public ClientSink {
 public:
  void attach(WsServer* server) { server_ = server; }
  bool send_text(ClientId c, const std::string& text) override { return server_->send_text(c, text); }
  bool send_binary(ClientId c, std::span<const std::uint8_t> frame) override {
    return server_->send_binary(c, frame.data(), frame.size());
  }
  std::size_t buffered_bytes(ClientId c) const override { return server_->buffered_bytes(c); }
  void close(ClientId c, std::uint16_t code, const std::string& reason) override {
    server_->close(c, code, reason);
  }

 private:
  WsServer* server_ = nullptr;
};

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

json bridge_json(const BridgeCounters& c, std::size_t clients) {
  return {{"connections", c.connections},
          {"disconnections", c.disconnections},
          {"clients", clients},
          {"forwarded", c.forwarded},
          {"forwarded_bytes", c.forwarded_bytes},
          {"dropped_slow_client", c.dropped_slow},
          {"max_drops_one_client", c.max_client_drops},
          {"clients_with_drops", c.clients_with_drops},
          {"closed_slow_client", c.closed_slow},
          {"malformed", c.malformed},
          {"unknown_ops", c.unknown_ops},
          {"bad_ids", c.bad_ids},
          {"client_publishes", c.publishes},
          {"refused_publishes", c.refused_publishes}};
}

json requests_json(const RequestCounters& c) {
  return {{"sent", c.sent},
          {"resent", c.resent},
          {"answered", c.answered},
          {"timed_out", c.timed_out},
          {"refused", c.refused}};
}

// Everything the server thread owns. `requests` is handed over once the run to watch is known (its writers
// live in that run's partition); until then client requests are refused.
struct ServerSide {
  ServerSink sink;
  std::unique_ptr<Bridge> bridge;
  std::unique_ptr<ControlRequests> requests;
  std::map<const std::string*, std::uint32_t> channel_of_topic;
  std::uint32_t tf_channel = 0, tf_reference_channel = 0, error_channel = 0;
  json counters() const {
    return {{"bridge", bridge_json(bridge->counters(), bridge->clients())},
            {"requests", requests_json(requests ? requests->counters() : RequestCounters{})}};
  }
  void report(const std::vector<RequestReport>& reports) {
    for (const RequestReport& r : reports) bridge->send_status(r.client, r.level, r.message);
  }
};

}  // namespace

std::string run_viz_node(const VizOptions& o, const std::function<bool()>& stop_requested) {
  const Model model = load_robot(o.robot);
  StaticFiles files(o.web_dir);
  files.add("robot.urdf", "application/xml", robot_description_urdf(model, {}));
  files.add("robot_reference.urdf", "application/xml",
            robot_description_urdf(model, {kReferencePrefix, "0.9 0.6 0.2 0.35"}));

  // Without a Reference topic on the bus, q_d comes from the controller's trajectory configuration.
  std::optional<JointwiseTrajectory> trajectory;
  if (!o.controller_config.empty()) {
    trajectory = controller::make_trajectory(controller::load_node_config(o.controller_config).trajectory,
                                             model.dof());
  }

  std::atomic<std::size_t> in_flight{0};
  std::uint64_t overload_drops = 0, tf_messages = 0, undecodable = 0, unplottable = 0;
  ServerSide side;
  // Declared before the server: the server thread's tasks point into the observer (its topic names), so
  // the server goes first, on every path out of here.
  std::unique_ptr<BusObserver> observer;
  std::unique_ptr<WsServer> server;
  const auto post = [&](std::function<void()> task) {
    if (in_flight.load(std::memory_order_relaxed) >= o.max_pending_samples) return false;
    in_flight.fetch_add(1, std::memory_order_relaxed);
    server->post([&in_flight, task = std::move(task)] {
      task();
      in_flight.fetch_sub(1, std::memory_order_relaxed);
    });
    return true;
  };

  BusObserverOptions bo;
  bo.topics_regex = o.topics_regex;
  bo.log = o.log;
  FrameTransformer measured(model, ""), reference(model, kReferencePrefix);
  const auto tf_period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.tf_rate_hz));
  Clock::time_point next_tf{}, next_tf_reference{};

  // At the derived rate, of the steps whose state and reference were both seen.
  TrackingError tracking;
  Clock::time_point next_error{};
  const auto track = [&](std::uint64_t receive_ns, JointsAtStep joints, bool is_reference) {
    const std::optional<TrackingErrorSample> e =
        is_reference ? tracking.add_reference(std::move(joints)) : tracking.add_state(std::move(joints));
    const auto now = Clock::now();
    if (!e || now < next_error) return;
    next_error = now + tf_period;
    if (!post([&side, receive_ns, message = tracking_error_json(*e)] {
          side.bridge->publish(side.error_channel, receive_ns, bytes_of(message));
        }))
      ++overload_drops;
  };

  const auto derive = [&](const ObservedSample& s, FrameTransformer& ft, Clock::time_point& next,
                          const Eigen::VectorXd& q, bool is_reference) {
    const auto now = Clock::now();
    if (now < next) return;
    next = now + tf_period;
    std::string message = ft.transforms_json(q, s.receive_ns);
    if (message.empty()) {
      ++unplottable;  // not one finite value per joint
      return;
    }
    ++tf_messages;
    const std::uint64_t stamp = s.receive_ns;
    if (!post([&side, is_reference, stamp, message = std::move(message)] {
          side.bridge->publish(is_reference ? side.tf_reference_channel : side.tf_channel, stamp,
                               bytes_of(message));
        }))
      ++overload_drops;
  };

  const auto on_topic = [&](const std::string& topic, const recorder::KnownType& type) {
    ChannelInfo c{0, topic, "cdr", std::string(type.name), std::string(msg::idl_text()), "omgidl"};
    const std::string* key = &topic;
    const bool latched = type.name == msg::MessageTraits<msg::ControllerStatus>::type_name ||
                         type.name == msg::MessageTraits<msg::WireStatus>::type_name ||
                         type.name == msg::MessageTraits<msg::PlantStatus>::type_name ||
                         type.name == msg::MessageTraits<msg::ParameterEstimate>::type_name;
    // Never dropped: a channel the server does not know would lose all its samples.
    server->post([&side, c, key, latched] {
      const std::uint32_t id = side.bridge->add_channel(c);
      side.channel_of_topic[key] = id;
      if (latched) side.bridge->set_latched(id);
    });
  };
  const auto on_sample = [&](ObservedSample& s) {
    const std::string_view type = s.type->name;
    try {
      if (type == msg::MessageTraits<msg::JointState>::type_name && *s.topic == o.state_topic) {
        const auto st = tp::deserialize<msg::JointState>(s.sample.cdr);
        derive(s, measured, next_tf, Eigen::VectorXd(tp::view(st->q)), false);
        track(s.receive_ns, {st->step, st->sim_time, tp::view(st->q)}, false);
        if (trajectory && std::isfinite(st->sim_time)) {
          // The reference the controller tracks, from its own trajectory configuration.
          const Eigen::VectorXd q_d = trajectory->at(st->sim_time).q;
          derive(s, reference, next_tf_reference, q_d, true);
          track(s.receive_ns, {st->step, st->sim_time, q_d}, true);
        }
      } else if (type == msg::MessageTraits<msg::Reference>::type_name && *s.topic == o.reference_topic) {
        const auto r = tp::deserialize<msg::Reference>(s.sample.cdr);
        derive(s, reference, next_tf_reference, Eigen::VectorXd(tp::view(r->q_d)), true);
        track(s.receive_ns, {r->step, r->sim_time, tp::view(r->q_d)}, true);
      } else if (type == msg::MessageTraits<msg::ControllerStatus>::type_name) {
        auto st = std::make_shared<tp::Sample<msg::ControllerStatus>>(
            tp::deserialize<msg::ControllerStatus>(s.sample.cdr));
        if (!post([&side, st] {
              if (side.requests) side.report(side.requests->on_controller_status(st->get()));
            }))
          ++overload_drops;
      } else if (type == msg::MessageTraits<msg::WireStatus>::type_name) {
        auto st =
            std::make_shared<tp::Sample<msg::WireStatus>>(tp::deserialize<msg::WireStatus>(s.sample.cdr));
        if (!post([&side, st] {
              if (side.requests) side.report(side.requests->on_wire_status(st->get()));
            }))
          ++overload_drops;
      }
    } catch (const std::invalid_argument&) {
      ++undecodable;  // still forwarded as it came
    }
    const std::string* topic = s.topic;
    const std::uint64_t stamp = s.receive_ns;
    if (!post([&side, topic, stamp, cdr = std::move(s.sample.cdr)] {
          const auto it = side.channel_of_topic.find(topic);
          if (it != side.channel_of_topic.end()) side.bridge->publish(it->second, stamp, bytes_of(cdr));
        }))
      ++overload_drops;
  };

  BridgeOptions bridge_options;
  bridge_options.max_queued_bytes = o.max_queued_bytes;
  bridge_options.metadata = {{"robot", model.name},
                             {"joints", std::to_string(model.dof())},
                             {"controllers", joined(o.controllers)},
                             {"state_topic", o.state_topic},
                             {"reference_topic", o.reference_topic},
                             {"domain", std::to_string(o.domain_id)},
                             {"run_id", o.find_run ? std::string() : o.participant.run_id},
                             {"robot_description_url", "/robot.urdf"}};
  for (const std::string& t : ControlRequests::topics()) bridge_options.publishable_topics.insert(t);
  side.bridge = std::make_unique<Bridge>(
      side.sink, bridge_options,
      [&side](ClientId c, const ClientChannel& ch, std::span<const std::uint8_t> p) {
        return side.requests ? side.requests->handle(c, ch, p, Clock::now())
                             : std::string("not watching a run yet (waiting for its nodes)");
      });
  const std::string frames_schema = frame_transforms_schema();
  const std::string string_schema =
      json{{"title", "std_msgs/String"}, {"type", "object"}, {"properties", {{"data", {{"type", "string"}}}}}}
          .dump();
  side.tf_channel =
      side.bridge->add_channel({0, "tf", "json", "foxglove.FrameTransforms", frames_schema, "jsonschema"});
  side.tf_reference_channel = side.bridge->add_channel(
      {0, "tf_reference", "json", "foxglove.FrameTransforms", frames_schema, "jsonschema"});
  side.error_channel = side.bridge->add_channel(
      {0, "tracking_error", "json", "ntvarm.TrackingError", tracking_error_schema(), "jsonschema"});
  for (const auto& [topic, file] : {std::pair{"robot_description", "robot.urdf"},
                                    std::pair{"robot_description_reference", "robot_reference.urdf"}}) {
    const std::uint32_t id =
        side.bridge->add_channel({0, topic, "json", "std_msgs/String", string_schema, "jsonschema"});
    side.bridge->set_latched(id);
    const std::string message = json{{"data", files.get(std::string("/") + file).body}}.dump();
    side.bridge->publish(id, realtime_ns(), bytes_of(message));
  }

  WsServerOptions so;
  so.bind_address = o.bind_address;
  so.port = o.port;
  so.max_message_bytes = o.max_message_bytes;
  WsServerHandlers handlers;
  handlers.on_open = [&side](ClientId c) { side.bridge->on_open(c); };
  handlers.on_close = [&side](ClientId c) { side.bridge->on_close(c); };
  handlers.on_text = [&side](ClientId c, const std::string& t) { side.bridge->on_text(c, t); };
  handlers.on_binary = [&side](ClientId c, const std::string& b) { side.bridge->on_binary(c, bytes_of(b)); };
  handlers.on_http = [&side, &files](const std::string& resource) {
    if (resource == "/stats") {
      return HttpResponse{200, "application/json", side.counters().dump()};
    }
    return files.get(resource);
  };
  handlers.log = o.log;
  server = std::make_unique<WsServer>(so, handlers);
  side.sink.attach(server.get());
  if (o.on_ready) o.on_ready(server->port());

  const auto started = Clock::now();
  // A duration the clock's nanoseconds cannot hold (past about 292 years) runs until stopped, as 0 does.
  const std::uint64_t duration_ns = recorder::seconds_to_ns_saturated(o.duration_s);
  const auto room = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::time_point::max() - started).count());
  const auto deadline = duration_ns > 0 && duration_ns < room
                            ? started + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::nanoseconds(static_cast<std::int64_t>(duration_ns)))
                            : Clock::time_point::max();
  const auto running = [&] { return !stop_requested() && Clock::now() < deadline; };

  // The participant and, unless given, the run it watches: its partition decides which loop's traffic the
  // readers and the request writers see, so both are made after it is known.
  tp::Participant participant =
      tp::node_participant(o.domain_id, o.loopback, {}, tp::as_observer(o.participant));
  std::optional<std::string> run_id;
  if (!o.find_run) {
    run_id = o.participant.run_id;
  } else {
    if (o.log)
      o.log("waiting for the nodes of a run on domain " + std::to_string(o.domain_id) +
            " (or give --run-id)");
    RunFinder finder(participant);
    while (!run_id && running()) {
      if (std::optional<FoundRun> found = finder.poll(std::chrono::milliseconds(100), Clock::now())) {
        participant.set_run_partition(tp::run_partition(found->run_id));
        run_id = found->run_id;
        std::string nodes;
        for (const std::string& n : found->nodes) nodes += (nodes.empty() ? "" : ", ") + n;
        const std::string line =
            "watching " + (run_id->empty() ? std::string("the nodes without a run id") : "run " + *run_id) +
            " (" + nodes + ")";
        if (o.log) o.log(line);
        server->post([&side, line, id = *run_id] {
          side.bridge->set_metadata("run_id", id);
          side.bridge->send_status_all(StatusLevel::info, line);
        });
      }
    }
  }
  if (run_id) {
    observer = std::make_unique<BusObserver>(std::move(participant), bo, on_topic, on_sample);
    server->post(
        [&side, &observer] { side.requests = std::make_unique<ControlRequests>(observer->participant()); });
  }

  auto next_tick = Clock::now();
  while (observer && running()) {
    observer->poll(std::chrono::milliseconds(20));
    if (Clock::now() >= next_tick) {
      next_tick = Clock::now() + std::chrono::milliseconds(100);
      server->post([&side] {
        if (side.requests) side.report(side.requests->tick(Clock::now()));
      });
    }
  }

  std::promise<json> counters;
  server->post([&] { counters.set_value(side.counters()); });
  json summary = counters.get_future().get();
  server.reset();  // joins the server thread before the objects its tasks use go
  summary["run_id"] = run_id ? json(*run_id) : json(nullptr);
  summary["samples"] = observer ? observer->samples() : std::uint64_t{0};
  summary["overload_drops"] = overload_drops;
  summary["frame_messages"] = tf_messages;
  summary["undecodable_samples"] = undecodable;
  summary["unplottable_states"] = unplottable;
  summary["skipped_topics"] = observer ? json(observer->skipped_topics()) : json::array();
  summary["wall_time_s"] = std::chrono::duration<double>(Clock::now() - started).count();
  return summary.dump();
}

}  // namespace ntvarm::viz
