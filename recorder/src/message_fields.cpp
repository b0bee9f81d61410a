#include "ntvarm/recorder/message_fields.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "ntvarm/transport/cdr.hpp"

namespace ntvarm::recorder {

namespace {

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

class Fields {
 public:
  template <class V>
  void operator()(const char* name, const V& v) {
    if constexpr (std::is_same_v<V, dds_sequence_double>) {
      Field f{name, true, {}, FieldKind::real};
      for (std::uint32_t i = 0; v._buffer != nullptr && i < v._length; ++i)
        f.values.push_back(number(v._buffer[i]));
      out.push_back(std::move(f));
    } else if constexpr (std::is_array_v<V>) {  // bounded string: char[N + 1], NUL-terminated
      out.push_back({name, false, {std::string(v, strnlen(v, sizeof v))}, FieldKind::text});
    } else if constexpr (std::is_same_v<V, bool>) {
      out.push_back({name, false, {v ? "1" : "0"}, FieldKind::integer});
    } else if constexpr (std::is_floating_point_v<V>) {
      out.push_back({name, false, {number(v)}, FieldKind::real});
    } else if constexpr (std::is_enum_v<V>) {
      out.push_back({name, false, {std::to_string(static_cast<long long>(v))}, FieldKind::integer});
    } else {
      static_assert(std::is_integral_v<V>);
      out.push_back({name, false, {std::to_string(v)}, FieldKind::integer});
    }
  }
  std::vector<Field> out;
};

#define F(member) f(#member, m.member)

void visit(const msg::JointState& m, Fields& f) {
  F(robot_id), F(step), F(sim_time), F(source_wall_time_ns), F(q), F(qd), F(q_true), F(qd_true), F(flags);
}
void visit(const msg::JointCommand& m, Fields& f) {
  F(robot_id), F(step), F(sequence_number), F(source), F(controller), F(source_wall_time_ns), F(tau),
      F(flags);
}
void visit(const msg::Reference& m, Fields& f) {
  F(robot_id), F(step), F(sim_time), F(q_d), F(qd_d), F(qdd_d);
}
void visit(const msg::ParameterEstimate& m, Fields& f) {
  F(robot_id), F(step), F(sim_time), F(estimator), F(parameters), F(rank), F(residual), F(condition_number),
      F(valid);
}
void visit(const msg::ControllerSelect& m, Fields& f) {
  F(robot_id), F(controller), F(at_step), F(blend_steps), F(request_id);
}
void visit(const msg::ControllerStatus& m, Fields& f) {
  F(robot_id), F(step), F(active), F(previous), F(switch_count), F(adaptive_state_norm), F(last_event),
      F(fallback_active), F(last_request_id), F(last_request_accepted);
}
void visit(const msg::PlantEvent& m, Fields& f) {
  F(robot_id), F(at_time), F(kind), F(link_index), F(values), F(event_id);
}
void visit(const msg::PlantStatus& m, Fields& f) {
  F(robot_id), F(step), F(sim_time), F(mode), F(hold_active), F(commands_applied), F(rejected_bad_size),
      F(rejected_not_finite), F(rejected_out_of_limits), F(rejected_wrong_source), F(rejected_wrong_step),
      F(late_commands), F(deadline_misses);
}
void visit(const msg::NodeStatus& m, Fields& f) {
  F(node), F(robot_id), F(role), F(state), F(step), F(detail), F(run_id);
}
void visit(const msg::SimControl& m, Fields& f) {
  F(robot_id), F(command), F(until_step), F(realtime_factor), F(request_id);
}

void visit(const msg::WireControl& m, Fields& f) {
  F(node), F(request_id), F(topic), F(direction), F(reset), F(settings), F(at_step);
}
// The nested active impairments are left out of the CSV: last_change says the same in words.
void visit(const msg::WireStatus& m, Fields& f) {
  F(node), F(topic), F(direction), F(relaying), F(input_topic), F(output_topic), F(type_name), F(mode),
      F(step), F(wall_time_ns), F(received), F(forwarded), F(dropped), F(duplicated), F(reordered),
      F(delayed), F(noised), F(rate_limited), F(held), F(superseded), F(change_count), F(last_request_id),
      F(last_request_accepted), F(last_change);
}

#undef F

template <msg::Message T>
bool try_decode(const KnownType& type, std::span<const std::byte> cdr, Fields& f) {
  if (type.name != msg::MessageTraits<T>::type_name) return false;
  const transport::Sample<T> s = transport::deserialize<T>(cdr);
  visit(s.get(), f);
  return true;
}

}  // namespace

std::vector<Field> decode_fields(const KnownType& type, std::span<const std::byte> cdr) {
  Fields f;
  const bool known =
      try_decode<msg::JointState>(type, cdr, f) || try_decode<msg::JointCommand>(type, cdr, f) ||
      try_decode<msg::Reference>(type, cdr, f) || try_decode<msg::ParameterEstimate>(type, cdr, f) ||
      try_decode<msg::ControllerSelect>(type, cdr, f) || try_decode<msg::ControllerStatus>(type, cdr, f) ||
      try_decode<msg::PlantEvent>(type, cdr, f) || try_decode<msg::PlantStatus>(type, cdr, f) ||
      try_decode<msg::NodeStatus>(type, cdr, f) || try_decode<msg::SimControl>(type, cdr, f) ||
      try_decode<msg::WireControl>(type, cdr, f) || try_decode<msg::WireStatus>(type, cdr, f);
  if (!known)
    throw std::invalid_argument("decode_fields: no field list for type '" + std::string(type.name) + "'");
  return std::move(f.out);
}

}  // namespace ntvarm::recorder
