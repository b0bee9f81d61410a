// The message types a relay can carry, found by type name or by the default topic of the type. JointState
// and JointCommand are impaired (the loop's traffic); every other ntvarm type is passed on unimpaired.
#pragma once

#include <span>
#include <string_view>

#include "ntvarm/msg/messages.hpp"

namespace ntvarm::wire {

enum class PayloadKind { joint_state, joint_command, pass_through };

struct WireMessageType {
  std::string_view name;           // short name, "JointState"
  std::string_view full_name;      // DDS type name, "ntvarm::msg::JointState"
  std::string_view default_topic;  // "ntvarm/joint_state"
  const dds_topic_descriptor_t* descriptor;
  PayloadKind kind;
};

std::span<const WireMessageType> wire_message_types();
/// By short or full name; nullptr when unknown.
const WireMessageType* find_message_type(std::string_view name);
/// The type whose default topic is `topic`; nullptr when none.
const WireMessageType* message_type_for_topic(std::string_view topic);

}  // namespace ntvarm::wire
