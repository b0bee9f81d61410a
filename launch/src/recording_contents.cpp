#include "ntvarm/launch/recording_contents.hpp"

#include <cstdint>
#include <map>
#include <set>
#include <span>
#include <tuple>

#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/msg/messages.hpp"
#include "ntvarm/transport/bounded_string.hpp"
#include "ntvarm/transport/cdr.hpp"

namespace ntvarm::launch {

using nlohmann::json;

namespace {

// The numbers one stream carried: each distinct value once, and how many samples there were in all.
struct Numbers {
  std::set<std::uint64_t> seen;
  std::uint64_t samples = 0;

  void add(std::uint64_t n) {
    ++samples;
    seen.insert(n);
  }
  json report(const char* first, const char* last) const {
    const std::uint64_t lo = *seen.begin(), hi = *seen.rbegin();
    return {{"samples", samples},
            {first, lo},
            {last, hi},
            {"missing", (hi - lo + 1) - seen.size()},
            {"repeated", samples - seen.size()}};
  }
};

std::span<const std::byte> as_bytes(std::span<const std::uint8_t> data) {
  return {reinterpret_cast<const std::byte*>(data.data()), data.size()};
}

}  // namespace

json recording_contents(const std::string& mcap_path) {
  mcap::Reader reader = mcap::Reader::open(mcap_path);
  // topic -> robot -> steps; topic -> (robot, source) -> sequence numbers.
  std::map<std::string, std::map<std::uint32_t, Numbers>> states;
  std::map<std::string, std::map<std::pair<std::uint32_t, std::string>, Numbers>> commands;
  std::map<std::string, std::uint64_t> undecodable;
  constexpr std::string_view kState = "ntvarm::msg::JointState", kCommand = "ntvarm::msg::JointCommand";
  reader.for_each_message({}, mcap::ReadOrder::kFile, [&](const mcap::MessageView& m) {
    if (m.schema == nullptr) return;
    const std::string& topic = m.channel.topic;
    try {
      if (m.schema->name == kState) {
        const auto s = transport::deserialize<msg::JointState>(as_bytes(m.data));
        states[topic][s->robot_id].add(s->step);
      } else if (m.schema->name == kCommand) {
        const auto c = transport::deserialize<msg::JointCommand>(as_bytes(m.data));
        commands[topic][{c->robot_id, std::string(transport::to_string_view(c->source))}].add(
            c->sequence_number);
      }
    } catch (const std::invalid_argument&) {
      ++undecodable[topic];
    }
  });
  json out = {{"states", json::object()}, {"commands", json::object()}, {"undecodable", undecodable}};
  for (const auto& [topic, robots] : states) {
    for (const auto& [robot, steps] : robots) {
      out["states"][topic][std::to_string(robot)] = steps.report("first_step", "last_step");
    }
  }
  for (const auto& [topic, streams] : commands) {
    for (const auto& [key, sequence] : streams) {
      out["commands"][topic][std::to_string(key.first)][key.second] =
          sequence.report("first_sequence", "last_sequence");
    }
  }
  return out;
}

}  // namespace ntvarm::launch
