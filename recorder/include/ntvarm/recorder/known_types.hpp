#pragma once
// The message types the recorder can record, play and export: every top-level type of ntvarm.idl, found by
// its DDS type name ("ntvarm::msg::JointState"), which is also the MCAP schema name.
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "ntvarm/mcap/records.hpp"
#include "ntvarm/msg/messages.hpp"

namespace ntvarm::recorder {

struct KnownType {
  std::string_view name;           // DDS type name = MCAP schema name
  std::string_view default_topic;  // where the ntvarm nodes publish it
  const dds_topic_descriptor_t* descriptor;
  // How the ntvarm nodes write it: latched (transient-local: the statuses), and in the default partition,
  // seen by every run (NodeStatus), rather than in the run's.
  bool latched = false;
  bool across_runs = false;
};

std::span<const KnownType> known_types();
// nullptr when the name is not an ntvarm message type.
const KnownType* find_type(std::string_view type_name);

inline constexpr std::string_view kSchemaEncoding = "omgidl";
inline constexpr std::string_view kMessageEncoding = "cdr";

// The schema record to store for a type: the whole ntvarm.idl (self-contained), encoding omgidl.
mcap::Bytes schema_data();

// Checks that a recorded channel can be decoded as one of the known types: message encoding cdr, a schema of
// encoding omgidl named after a known type whose text defines that struct. Returns the type, or the reason it
// cannot be used (naming the channel) in `error`.
const KnownType* resolve_channel(const mcap::Channel& channel, const mcap::Schema* schema,
                                 std::string& error);

}  // namespace ntvarm::recorder
