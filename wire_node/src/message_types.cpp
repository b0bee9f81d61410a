#include "ntvarm/wire/message_types.hpp"

#include <array>

namespace ntvarm::wire {

namespace {

template <msg::Message T>
constexpr WireMessageType entry(PayloadKind kind = PayloadKind::pass_through) {
  constexpr std::string_view full = msg::MessageTraits<T>::type_name;
  return {full.substr(full.rfind(':') + 1), full, msg::MessageTraits<T>::default_topic,
          &msg::MessageTraits<T>::descriptor(), kind};
}

}  // namespace

std::span<const WireMessageType> wire_message_types() {
  static const std::array<WireMessageType, 12> types = {
      entry<msg::JointState>(PayloadKind::joint_state),
      entry<msg::JointCommand>(PayloadKind::joint_command),
      entry<msg::Reference>(),
      entry<msg::ParameterEstimate>(),
      entry<msg::ControllerSelect>(),
      entry<msg::ControllerStatus>(),
      entry<msg::PlantEvent>(),
      entry<msg::PlantStatus>(),
      entry<msg::NodeStatus>(),
      entry<msg::SimControl>(),
      entry<msg::WireControl>(),
      entry<msg::WireStatus>(),
  };
  return types;
}

const WireMessageType* find_message_type(std::string_view name) {
  for (const WireMessageType& t : wire_message_types()) {
    if (t.name == name || t.full_name == name) return &t;
  }
  return nullptr;
}

const WireMessageType* message_type_for_topic(std::string_view topic) {
  for (const WireMessageType& t : wire_message_types()) {
    if (t.default_topic == topic) return &t;
  }
  return nullptr;
}

}  // namespace ntvarm::wire
