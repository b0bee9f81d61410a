#include "ntvarm/recorder/known_types.hpp"

#include <array>
#include <regex>

#include "ntvarm/msg/idl_text.hpp"

namespace ntvarm::recorder {

namespace {

template <msg::Message T>
constexpr KnownType entry(bool latched = false, bool across_runs = false) {
  return {msg::MessageTraits<T>::type_name, msg::MessageTraits<T>::default_topic,
          &msg::MessageTraits<T>::descriptor(), latched, across_runs};
}

const std::array<KnownType, 12>& table() {
  static const std::array<KnownType, 12> types = {
      entry<msg::JointState>(),        entry<msg::JointCommand>(),     entry<msg::Reference>(),
      entry<msg::ParameterEstimate>(), entry<msg::ControllerSelect>(), entry<msg::ControllerStatus>(true),
      entry<msg::PlantEvent>(),        entry<msg::PlantStatus>(true),  entry<msg::NodeStatus>(true, true),
      entry<msg::SimControl>(),        entry<msg::WireControl>(),      entry<msg::WireStatus>(true),
  };
  return types;
}

// Does the IDL text define `struct <short name>` inside modules ntvarm and msg? A light check (not a parser):
// enough to reject a schema that is not ntvarm.idl or lost the type, before decoding with our descriptor.
bool defines_struct(std::string_view idl, std::string_view type_name) {
  const std::string_view prefix = "ntvarm::msg::";
  if (!type_name.starts_with(prefix)) return false;
  const std::string short_name(type_name.substr(prefix.size()));
  const std::string text(idl);
  const std::regex module_ntvarm(R"(\bmodule\s+ntvarm\s*\{)"), module_msg(R"(\bmodule\s+msg\s*\{)");
  const std::regex structure("\\bstruct\\s+" + short_name + "\\s*\\{");
  return std::regex_search(text, module_ntvarm) && std::regex_search(text, module_msg) &&
         std::regex_search(text, structure);
}

}  // namespace

std::span<const KnownType> known_types() { return table(); }

const KnownType* find_type(std::string_view type_name) {
  for (const KnownType& t : table()) {
    if (t.name == type_name) return &t;
  }
  return nullptr;
}

mcap::Bytes schema_data() {
  const std::string_view idl = msg::idl_text();
  return mcap::Bytes(idl.begin(), idl.end());
}

const KnownType* resolve_channel(const mcap::Channel& channel, const mcap::Schema* schema,
                                 std::string& error) {
  const std::string where = "channel " + std::to_string(channel.id) + " '" + channel.topic + "'";
  if (channel.message_encoding != kMessageEncoding) {
    error = where + ": message encoding '" + channel.message_encoding + "' is not cdr";
    return nullptr;
  }
  if (schema == nullptr) {
    error = where + ": no schema (id " + std::to_string(channel.schema_id) + ")";
    return nullptr;
  }
  if (schema->encoding != kSchemaEncoding) {
    error = where + ": schema '" + schema->name + "' has encoding '" + schema->encoding + "', not omgidl";
    return nullptr;
  }
  const KnownType* type = find_type(schema->name);
  if (type == nullptr) {
    error = where + ": unknown type '" + schema->name + "' (not an ntvarm::msg type)";
    return nullptr;
  }
  const std::string_view idl(reinterpret_cast<const char*>(schema->data.data()), schema->data.size());
  if (!defines_struct(idl, type->name)) {
    error = where + ": the omgidl schema does not parse as a definition of " + std::string(type->name);
    return nullptr;
  }
  error.clear();
  return type;
}

}  // namespace ntvarm::recorder
